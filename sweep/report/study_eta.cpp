#include "report/study_eta.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "driver/progress_view.h"
#include "driver/work_left.h"

namespace wetsweep {

namespace fs = std::filesystem;
using wetstore::RunState;

bool is_adaptive(const wetstore::Store& store, std::int64_t id) {
  for (const std::string& name : store.study_names()) {
    if (store.study_id(name) != id) continue;
    const auto def = nlohmann::json::parse(store.study_definition(name), nullptr, false);
    const std::string m = def.is_object() ? def.value("measurement", "") : "";
    return m == "F_s_bisection" || m == "F_s_design" || m == "F_f_branches";
  }
  return false;
}

std::string study_eta(const wetstore::Store& store, std::int64_t id, const fs::path& root,
                      int workers) {
  const std::string backend = store.study_backend(id).first;
  const bool adaptive = is_adaptive(store, id);
  const wetstore::Store::Totals t = store.totals(id);
  const double spent = t.wall_seconds;
  double left = t.pending_cost;  // the runs begun have less left: their progress says how much
  for (const RunState state : {RunState::kRunning, RunState::kInterrupted}) {
    for (const auto& r : store.runs(id, state)) left += work_left(r, root);
  }
  std::string s = fmt::format("  worker time {} spent", format_duration(spent));
  if (left <= 0) return s + ", nothing left" + (adaptive ? " that is registered" : "");
  std::optional<Speed> speed = measured_speed(store, id);
  if (!speed) speed = measured_speed(store, std::nullopt);
  if (!speed) {  // nothing finished yet: the speed its unfinished runs last reported
    double sum = 0;
    int n = 0;
    for (const RunState state : {RunState::kRunning, RunState::kInterrupted}) {
      for (const auto& r : store.runs(id, state)) {
        const auto p = read_progress(root / r.run_id);
        if (p && p->particle_steps_per_second > 0) {
          sum += p->particle_steps_per_second;
          ++n;
        }
      }
    }
    if (n > 0) speed = Speed{sum / n, fmt::format("as {} of its unfinished runs last ran", n)};
  }
  if (!speed) {
    return s + fmt::format("; {:.3g} particle-steps left, at a speed not measured yet (no run "
                           "of this store has finished; launch --dry-run times this machine)",
                           left);
  }
  const double worker_seconds = left / speed->particle_steps_per_second;
  s += fmt::format("; at most {} left at {:.3g} particle-steps/s per worker ({})",
                   format_duration(worker_seconds), speed->particle_steps_per_second,
                   speed->source);
  s += backend == "local"
           ? fmt::format(": ETA at most {} on {} workers", format_duration(worker_seconds / workers),
                         workers)
           : ": on " + backend + " the cluster decides how many run at once";
  if (adaptive) s += " (adaptive: later rounds add runs; this counts those registered)";
  return s;
}


}  // namespace wetsweep
