#include "report/fluidization.h"

#include "estimate/threshold_fit.h"
#include "report/threshold_report.h"

namespace wetsweep {

using nlohmann::json;

std::map<std::string, std::vector<ThresholdTrial>> fluidization_trials(
    const std::vector<wetstore::RunRecord>& runs,
    const std::map<std::string, wetstore::RunResult>& results,
    const std::map<std::string, wetstore::Branch>& branches,
    const std::set<std::string>& withheld) {
  std::map<std::string, std::int64_t> seed_of;
  for (const wetstore::RunRecord& r : runs) seed_of[r.run_id] = r.seed;
  std::map<std::string, std::vector<ThresholdTrial>> out;
  for (const wetstore::RunRecord& run : runs) {
    if (withheld.count(run.run_id) || run.state != wetstore::RunState::kDone) continue;
    const auto r = results.find(run.run_id);
    if (r == results.end() || !r->second.F_f) continue;
    const wetstore::CriticalValue& c = *r->second.F_f;
    if (!(c.high > c.low)) continue;
    // A branch is its parent's packing kicked by velocity noise: its seed is the parent's,
    // so that n branches of one packing are never read as n packings.
    // Each branch is its own trajectory, so two that disagree at one force both count.
    std::int64_t seed = run.seed;
    int trajectory = 0;
    if (const auto b = branches.find(run.run_id); b != branches.end()) {
      if (const auto p = seed_of.find(b->second.parent_run_id); p != seed_of.end()) seed = p->second;
      trajectory = b->second.branch + 1;
    }
    out[run.point_json].push_back({seed, c.low, 1, true, 0, trajectory});
    out[run.point_json].push_back({seed, c.high, 1, false, -1, trajectory});
  }
  return out;
}

json fluidization_point_json(const std::vector<ThresholdTrial>& trials) {
  FitOptions options;
  options.quantity = "F_f";
  options.one_bracket_per_trajectory = true;
  // The brackets' verdicts have no time: one estimate, at the ramps' own resolution.
  const ThresholdEstimate e = estimate_threshold(trials, 1.0, options);
  json j = estimate_json(e, "F_f");
  j.erase("T");
  j["source"] =
      "ramp-up brackets: each packing's F_f between the last step it stayed arrested at and the "
      "first it flowed at; branches of one parent are trials of one packing";
  j["seed_brackets"] = brackets_json(e);
  return j;
}

std::map<std::string, json> fluidization_points(const wetstore::Store& store,
                                                std::int64_t study_id,
                                                const std::map<std::string, std::string>& withheld) {
  std::map<std::string, wetstore::RunResult> results;
  for (auto& r : store.results(study_id)) results[r.run_id] = r;
  std::map<std::string, json> out;
  for (const auto& [point, trials] :
       fluidization_trials(store.runs(study_id), results, store.branches_in(study_id),
                           withheld_ids(withheld))) {
    out[point] = fluidization_point_json(trials);
  }
  return out;
}

}  // namespace wetsweep
