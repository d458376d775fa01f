#include "tools/spec_command.h"

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "contract/json_depth.h"
#include "contract/spec_answer.h"
#include "engine/engine.h"
#include "spec/spec_error.h"
#include "spec/spec_json.h"

namespace wetsim {
namespace {

const char* stage_kind(const ForcingStage& st) {
  if (st.schedule == "fixed") return wetcontract::kStageFixed;
  if (st.schedule == "quench") return wetcontract::kStageQuench;
  return st.stop < st.start ? wetcontract::kStageRampDown : wetcontract::kStageRampUp;
}

// The forcing time a stage runs at most: a fixed or quench stage's duration as the spec says
// it; a ramp's, that of its steps in the plan (the initial hold, then one hold per force).
double stage_duration(std::int32_t stage, const ForcingStage& st, const Engine& e) {
  if (st.schedule != "ramp") return st.duration;
  double t = 0;
  for (const ForcingStep& p : e.plan()) {
    if (p.stage == stage) t += static_cast<double>(p.steps) * e.dt();
  }
  return t;
}

wetcontract::SpecAnswer describe(const RunSpec& s) {
  const Engine e(s);
  wetcontract::SpecAnswer a;
  a.hash = spec_hash_hex(s);
  a.spec = spec_to_json(s);
  a.n_disks = static_cast<std::int64_t>(Engine::disk_count(s.model));
  a.dt = e.dt();
  a.planned_steps = e.planned_steps();
  a.threads = s.numerics.threads;
  a.phi = s.model.phi;
  a.epsilon = s.model.epsilon;
  a.L = s.model.L;
  a.seed = s.preparation.seed;
  for (std::size_t k = 0; k < s.forcing.stages.size(); ++k) {
    const ForcingStage& st = s.forcing.stages[k];
    a.stages.push_back({stage_kind(st), stage_duration(static_cast<std::int32_t>(k), st, e)});
  }
  return a;
}

}  // namespace

int print_spec(const std::string& path) {
  const RunSpec s = spec_from_file(path);
  const wetcontract::SpecAnswer d = describe(s);
  std::cout << d.spec.dump(2) << "\n"
            << fmt::format("hash {}, {} disks, dt {}, at most {} steps\n", d.hash, d.n_disks,
                           nlohmann::json(d.dt).dump(), d.planned_steps);
  return 0;
}

int spec_batch(std::istream& in, std::ostream& out) {
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json reply;
    try {
      if (wetcontract::json_nesting_depth(line) > wetcontract::kMaxJsonDepth) {
        throw SpecError(fmt::format("spec: nests arrays and objects more than {} deep",
                                    wetcontract::kMaxJsonDepth));
      }
      reply = wetcontract::write_document(describe(spec_from_json(nlohmann::json::parse(line))));
    } catch (const nlohmann::json::parse_error& e) {
      reply = wetcontract::spec_error_reply(std::string("spec: not valid JSON: ") + e.what());
    } catch (const std::exception& e) {
      reply = wetcontract::spec_error_reply(e.what());
    }
    out << reply.dump() << "\n";
  }
  out.flush();
  return 0;
}

}  // namespace wetsim
