#include "study/registration.h"

namespace wetsweep {

wetstore::RunRecord run_record(const PlannedRun& p) {
  wetstore::RunRecord r;
  r.run_id = p.run_id;
  r.spec_json = p.canonical_text;
  r.point_json = p.point.dump();
  r.state_point = p.state_point;
  r.cost = p.cost;
  r.threads = p.threads;
  r.seed = static_cast<std::int64_t>(p.seed);
  r.final_stage_duration = p.stages.empty() ? 0 : p.stages.back().duration;
  return r;
}

int register_runs(wetstore::Store& store, std::int64_t study, const std::vector<PlannedRun>& runs) {
  int added = 0;
  store.transaction([&] {
    for (const PlannedRun& p : runs) {
      added += store.insert_run(run_record(p));
      store.link_run(study, p.run_id, p.point.dump());
    }
  });
  return added;
}

}  // namespace wetsweep
