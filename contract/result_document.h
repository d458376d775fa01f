// result.json: what a run ended with, written last and atomically by wetsim (its presence
// means the run folder is complete) and read by the driver, the reports and the scripts. Its
// members are listed once, in `fields`; its last member is its checksum (result_checksum.h),
// which is not a field: it covers the others.
//
// Format 2 (this one) says whether the run ended (`status`: done or failed) apart from what a
// finished run found (`outcome`: the verdict of its last forcing step: fluid, arrested or
// undetermined). Format 1, written before the format member existed, put a fixed-force run's
// verdict in `status` ("done" for fluid, "arrested", "undetermined") and every finished run's
// last verdict in `final_state`; read_result reads both.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "contract/build_record.h"
#include "contract/document_fields.h"
#include "contract/shared_fields.h"

namespace wetcontract {

inline constexpr int kResultFormat = 2;

inline constexpr const char* kStatusDone = "done";
inline constexpr const char* kStatusFailed = "failed";
inline constexpr const char* kOutcomeFluid = "fluid";
inline constexpr const char* kOutcomeArrested = "arrested";
inline constexpr const char* kOutcomeUndetermined = "undetermined";

struct CriticalForce {
  using is_document = void;
  static constexpr const char* kDescription =
      "A critical force and the bracket of the ramp's steps it lies in.";
  double estimate = 0, low = 0, high = 0;
  template <class V, class Self>
  static void fields(V& v, Self& s) {
    v("estimate", s.estimate, "Midpoint of the bracket, in units of F_e.");
    v("low", s.low, "Force of the step on the low side of the transition.");
    v("high", s.high, "Force of the step on the high side of the transition.");
  }
};

struct CriticalForces {
  using is_document = void;
  static constexpr const char* kDescription = "The critical forces the ramps bracket.";
  std::optional<CriticalForce> F_s, F_f;
  template <class V, class Self>
  static void fields(V& v, Self& s) {
    v("F_s", s.F_s, "Solidification: the first arrested step of the first ramp down.");
    v("F_f", s.F_f, "Fluidization: the first fluid step of a ramp up after arrest.");
  }
};

struct StepRecord {
  using is_document = void;
  static constexpr const char* kDescription = "One finished forcing step.";
  std::int64_t stage = 0;
  std::string kind;  // fixed, initial_hold, ramp_step or quench
  double F_e = 0, t_start = 0, t_end = 0;
  std::optional<double> dvy, dvy_harmonic;  // null where a column bin stayed empty
  double rupture_rate_per_disk = 0;
  std::optional<double> arrest_time;
  std::string state;  // fluid, arrested or undetermined
  template <class V, class Self>
  static void fields(V& v, Self& s) {
    v("stage", s.stage, "Index of the forcing stage the step belongs to.");
    v("kind", s.kind,
      "fixed (a fixed-force stage), initial_hold or ramp_step (of a ramp) or quench.");
    v("F_e", s.F_e, "Amplitude of the body force during the step.");
    v("t_start", s.t_start, "Forcing time at the step's start (tau).");
    v("t_end", s.t_end, "Forcing time at the step's end (tau).");
    v("dvy", s.dvy, "Delta v_y over the step's second half; null where it is not defined.");
    v("dvy_harmonic", s.dvy_harmonic, "The first harmonic's estimate of Delta v_y.");
    v("rupture_rate_per_disk", s.rupture_rate_per_disk,
      "Bridge ruptures per disk per tau over the step's second half.");
    v("arrest_time", s.arrest_time,
      "Arrested by the early stop: the time from the step's start to the start of the quiet "
      "window that ended it (tau); else null.");
    v("state", s.state, "The step's verdict: fluid, arrested or undetermined.");
  }
};

struct RunPerformance {
  using is_document = void;
  static constexpr const char* kDescription = "How fast the run went (its last session).";
  double wall_seconds = 0, particle_steps_per_second = 0;
  std::int64_t neighbour_rebuilds_this_session = 0;
  int threads = 1;
  template <class V, class Self>
  static void fields(V& v, Self& s) {
    v("wall_seconds", s.wall_seconds, "Wall-clock seconds over all sessions of the run.");
    v("particle_steps_per_second", s.particle_steps_per_second,
      "Disks times steps per wall-clock second.");
    v("neighbour_rebuilds_this_session", s.neighbour_rebuilds_this_session,
      "Neighbour-list rebuilds since the last start or resume.");
    v("threads", s.threads, "Threads of the force loop.");
  }
};

struct ResultDocument {
  using is_document = void;
  static constexpr const char* kDescription =
      "result.json: how a run ended, written last and atomically by wetsim.";
  int format = kResultFormat;
  std::string spec_hash;  // the run id
  std::string status = kStatusDone;
  std::optional<std::string> outcome;  // a finished run's last verdict
  std::optional<std::string> error;    // a failed run's reason ...
  std::optional<int> exit_code;        // ... and wetsim's exit status
  std::int64_t n_disks = 0;
  double phi_actual = 0, dt = 0;
  std::string integrator;
  std::uint64_t steps_taken = 0;
  RunPerformance performance;
  std::vector<StepRecord> steps;
  CriticalForces critical;
  std::optional<double> max_overlap;
  std::optional<BuildRecord> build;  // absent in files written before it was recorded
  template <class V, class Self>
  static void fields(V& v, Self& s) {
    v("format", s.format, "The format of this file (2; files without it are format 1).");
    v("spec_hash", s.spec_hash, shared_fields::kRunId);
    v("status", s.status, "done (the run ended) or failed (error and exit_code say why).");
    v("outcome", s.outcome,
      "A finished run's verdict, that of its last forcing step: fluid, arrested or "
      "undetermined (Delta v_y not defined; never counted as fluid). null when failed.");
    v("error", s.error, "Why the run failed; null when done.");
    v("exit_code", s.exit_code, "wetsim's exit status for the failure; null when done.");
    v("n_disks", s.n_disks, shared_fields::kDisks);
    v("phi_actual", s.phi_actual, "Packing fraction of the disks as placed.");
    v("dt", s.dt, shared_fields::kTimeStep);
    v("integrator", s.integrator, "The integrator that ran.");
    v("steps_taken", s.steps_taken, "Integration steps taken (where it failed, for a failure).");
    v("performance", s.performance, RunPerformance::kDescription);
    v("steps", s.steps, "The finished forcing steps, in order (empty for a failure).");
    v("critical", s.critical, CriticalForces::kDescription);
    v("max_overlap", s.max_overlap, "Largest overlap seen, in units of the small radius.");
    v("build", s.build,
      "What made the session that ended the run: wetsim's build, the pair kernel that ran and "
      "the host (null in files written before it was recorded).");
  }
};

// Reads result.json of either format into format 2; throws DocumentError naming the member.
// `where` names the file in the message.
inline ResultDocument read_result(nlohmann::json j, const std::string& where) {
  if (j.is_object() && !j.contains("format")) {  // format 1
    const std::string status = j.value("status", std::string());
    if (status != kStatusFailed) {
      j["status"] = kStatusDone;
      if (j.contains("final_state")) {
        j["outcome"] = j["final_state"];
      } else if (!status.empty()) {  // "done" meant fluid only for a fixed-force run
        j["outcome"] = status == kStatusDone ? kOutcomeFluid : status;
      }
    }
    if (!j.contains("steps")) j["steps"] = nlohmann::json::array();
    if (!j.contains("critical")) j["critical"] = nlohmann::json::object();
    j["format"] = 1;
  }
  ResultDocument d = read_document<ResultDocument>(j, where);
  const auto refuse = [&](const char* member, const std::string& why) {
    throw DocumentError(fmt::format("{}.{}: {}", where, member, why));
  };
  if (d.format < 1 || d.format > kResultFormat)
    refuse("format", fmt::format("{} is not a format this build reads (1 to {})", d.format,
                                 kResultFormat));
  if (d.status == kStatusDone) {
    if (!d.outcome) refuse("outcome", "missing for a finished run");
    if (*d.outcome != kOutcomeFluid && *d.outcome != kOutcomeArrested &&
        *d.outcome != kOutcomeUndetermined)
      refuse("outcome", fmt::format("\"{}\" is not fluid, arrested or undetermined", *d.outcome));
  } else if (d.status != kStatusFailed) {
    refuse("status", fmt::format("\"{}\" is not done or failed", d.status));
  }
  return d;
}

// What a run found, in the physicist's terms, for wetsim's last line, inspect and the driver's
// log: "arrested at F_e = 0.0085, <Delta v_y> = 0.0012, after 340 tau", "F_s = 0.00875 in
// [0.0085, 0.009]", or why it failed.
inline std::string describe_outcome(const ResultDocument& d) {
  if (d.status == kStatusFailed)
    return fmt::format("failed (exit {}): {}", d.exit_code.value_or(0), d.error.value_or("?"));
  std::string s = d.outcome.value_or("?");
  if (!d.steps.empty() && d.steps.back().kind == "fixed") {
    const StepRecord& st = d.steps.back();
    s += fmt::format(" at F_e = {:.6g}", st.F_e);
    if (st.dvy) s += fmt::format(", <Delta v_y> = {:.3g}", *st.dvy);
    if (st.arrest_time) s += fmt::format(", after {:.4g} tau", *st.arrest_time);
  }
  for (const auto& [name, c] :
       {std::pair{"F_s", d.critical.F_s}, std::pair{"F_f", d.critical.F_f}}) {
    if (c) s += fmt::format(", {} = {:.6g} in [{:.6g}, {:.6g}]", name, c->estimate, c->low, c->high);
  }
  return s;
}

}  // namespace wetcontract
