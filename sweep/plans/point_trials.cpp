#include "plans/point_trials.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "contract/result_document.h"

namespace wetsweep {
namespace {

using wetstore::RunState;

// When an arrested trial's early stop found it at rest; its length where the stored result
// does not say (arrested by the end, no earlier).
double arrest_time(const std::string& result_json, double length) {
  try {
    const wetcontract::ResultDocument d =
        wetcontract::read_result(nlohmann::json::parse(result_json), "the stored result.json");
    return !d.steps.empty() && d.steps.back().arrest_time ? *d.steps.back().arrest_time : length;
  } catch (const std::exception&) {
    return length;
  }
}

}  // namespace

std::map<std::string, PointTrials> trials_by_point(const wetstore::Store& store,
                                                   std::int64_t study_id,
                                                   const std::set<std::string>& withheld) {
  std::map<std::string, PointTrials> out;
  for (const wetstore::BisectionChain& c : store.chains(study_id)) {
    PointTrials& p = out[c.point_json];
    for (const wetstore::BisectionTrial& t : store.trials(study_id, c.chain)) {
      if (withheld.count(t.run_id)) continue;
      const auto run = store.run(t.run_id);
      if (!run) continue;
      if (run->state == RunState::kFailed) {
        p.failed.push_back(fmt::format("{} at F_e = {:.6g}: {}", t.run_id, t.F_e, run->error));
        continue;
      }
      if (run->state != RunState::kDone) {
        p.running.push_back({c.seed, t.F_e});
        continue;
      }
      const auto res = store.result(t.run_id);
      if (!res) continue;
      if (res->outcome == wetcontract::kOutcomeUndetermined) {
        p.undetermined.push_back(t.run_id);
        continue;
      }
      ThresholdTrial tr;
      tr.seed = c.seed;
      tr.F = t.F_e;
      tr.length = run->final_stage_duration;
      tr.arrested = res->outcome == wetcontract::kOutcomeArrested;
      if (tr.arrested) tr.arrest_time = arrest_time(res->result_json, tr.length);
      p.worker_seconds += run->wall_seconds;
      p.done.push_back(tr);
    }
  }
  return out;
}

}  // namespace wetsweep
