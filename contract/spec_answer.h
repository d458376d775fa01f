// The answer of `wetsim spec --batch`, one JSON line per spec read: all that the driver
// learns about a spec. The driver never reads a spec's keys itself; it asks wetsim, which
// alone knows the rules (defaults, ranges, the hash), and plans from this answer. A spec
// wetsim refuses gets {"error": "spec: <key path>: <why>"} instead.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "contract/document_fields.h"
#include "contract/shared_fields.h"

namespace wetcontract {

// A forcing stage as the planner sees it.
inline constexpr const char* kStageFixed = "fixed";
inline constexpr const char* kStageRampDown = "ramp_down";  // stop < start
inline constexpr const char* kStageRampUp = "ramp_up";      // stop > start
inline constexpr const char* kStageQuench = "quench";

struct StageAnswer {
  using is_document = void;
  static constexpr const char* kDescription = "One forcing stage as the planner sees it.";
  std::string kind;   // kStage*
  double duration = 0;
  template <class V, class Self>
  static void fields(V& v, Self& s) {
    v("kind", s.kind, "fixed, ramp_down, ramp_up or quench.");
    v("duration", s.duration,
      "Forcing time the stage runs at most (tau): a fixed or quench stage's duration as the "
      "spec says it; a ramp's holds, in whole time steps.");
  }
};

struct SpecAnswer {
  using is_document = void;
  static constexpr const char* kDescription =
      "One answer of wetsim spec --batch: what the driver knows of a spec.";
  std::string hash;      // the run id
  nlohmann::json spec;   // canonical: every default filled in, to be run as it is
  std::int64_t n_disks = 0;
  double dt = 0;
  std::uint64_t planned_steps = 0;
  int threads = 1;
  double phi = 0, epsilon = 0, L = 0;
  std::uint64_t seed = 0;
  std::vector<StageAnswer> stages;  // in order
  template <class V, class Self>
  static void fields(V& v, Self& s) {
    v("hash", s.hash, shared_fields::kRunId);
    v("spec", s.spec, "The canonical spec: every default filled in, keys sorted.");
    v("n_disks", s.n_disks, shared_fields::kDisks);
    v("dt", s.dt, shared_fields::kTimeStep);
    v("planned_steps", s.planned_steps, "Integration steps the run takes at most.");
    v("threads", s.threads, "Cores the run occupies (numerics.threads).");
    v("phi", s.phi, "Packing fraction of the state point (model.phi).");
    v("epsilon", s.epsilon, "Bridge rupture distance of the state point (model.epsilon).");
    v("L", s.L, "Box side of the state point (model.L).");
    v("seed", s.seed, "Seed of the preparation (preparation.seed).");
    v("stages", s.stages, "The forcing stages in order.");
  }
};

// One line of the batch's answer: the spec's description, or why wetsim refused it.
struct SpecReply {
  std::optional<SpecAnswer> answer;
  std::string error;
};

inline nlohmann::json spec_error_reply(const std::string& error) { return {{"error", error}}; }

inline SpecReply read_spec_reply(const nlohmann::json& j, const std::string& where) {
  if (j.is_object() && j.contains("error")) {
    if (!j["error"].is_string()) throw DocumentError(where + ".error: not a string");
    return {std::nullopt, j["error"].get<std::string>()};
  }
  return {read_document<SpecAnswer>(j, where), ""};
}

}  // namespace wetcontract
