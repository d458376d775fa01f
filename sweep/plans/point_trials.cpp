#include "plans/point_trials.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

namespace wetsweep {

using nlohmann::json;
using wetstore::RunState;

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
      if (res->status == "undetermined") {
        p.undetermined.push_back(t.run_id);
        continue;
      }
      ThresholdTrial tr;
      tr.seed = c.seed;
      tr.F = t.F_e;
      const json spec = json::parse(run->spec_json);
      tr.length = spec["forcing"]["schedule"].back()["duration"].get<double>();
      tr.arrested = res->status == "arrested";
      if (tr.arrested) {
        const json r = json::parse(res->result_json, nullptr, false);
        const json* steps = r.is_object() && r.contains("steps") ? &r["steps"] : nullptr;
        const json* last = steps && steps->is_array() && !steps->empty() ? &steps->back() : nullptr;
        tr.arrest_time = last && last->contains("arrest_time") && (*last)["arrest_time"].is_number()
                             ? (*last)["arrest_time"].get<double>()
                             : tr.length;  // not recorded: arrested by the end, no earlier
      }
      p.worker_seconds += run->wall_seconds;
      p.done.push_back(tr);
    }
  }
  return out;
}

}  // namespace wetsweep
