#include "driver/driver.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "driver/driver_lock.h"
#include "driver/progress_view.h"
#include "driver/session.h"
#include "driver/worker_pool.h"
#include "plans/adaptive_plan.h"
#include "plans/branch_plan.h"
#include "run_store.h"
#include "study/registration.h"
#include "study/spec_oracle.h"
#include "study/study.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetstore::Store;

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const StudyError& e) {
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 2;
  } catch (const LockError& e) {
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const wetstore::StoreError& e) {
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  }
}

// The runs a launch would register, with their cost; nothing is written. Planned steps are
// an upper bound (ramps that stop at their transition end earlier), so is the time.
int list_runs(const Study& study, const std::vector<PlannedRun>& planned,
              const DriverOptions& opt) {
  double total = 0;
  for (const PlannedRun& p : planned) {
    std::cout << fmt::format("{} {:>6} disks {:>11} steps  dt {:<7} {}\n", p.run_id, p.n_disks,
                             p.planned_steps, p.dt, p.point.dump());
    total += p.cost;
  }
  const int workers = opt.jobs > 0 ? opt.jobs : WorkerPool::usable_cores();
  std::cout << fmt::format(
      "study {}: {} runs, at most {:.3g} particle-steps; at {:.3g} particle-steps/s per worker "
      "on {} workers: at most {}{}\n",
      study.name, planned.size(), total, opt.dry_run_speed, workers,
      format_duration(total / (opt.dry_run_speed * workers)),
      study.bisection  ? " (these are the chains' first trials; later rounds add about as much "
                         "per round)"
      : study.branches ? fmt::format(" (the parents only; their {} branches each come on top)",
                                     study.branches->count)
                       : std::string());
  return 0;
}

// The branches' forcing is checked before anything runs, on a branch of the first parent:
// wetsim's verdict, reported at branches.forcing, and it must ramp up.
void check_branches(const Study& study, const PlannedRun& parent, const DriverOptions& opt) {
  const PlannedRun b =
      plan_specs({branch_spec(parent.canonical, parent.run_id, *study.branches, 0)}, {parent.point},
                 find_wetsim(opt.wetsim), fmt::format("study {}: branches", study.file))
          .front();
  for (const json& st : b.canonical["forcing"]["schedule"]) {
    if (st["schedule"] == "ramp" && st["stop"].get<double>() > st["start"].get<double>()) return;
  }
  throw StudyError(
      fmt::format("study {}: branches.forcing: needs a ramp up (stop > start)", study.file));
}

}  // namespace

int launch(const std::string& study_file, const DriverOptions& opt) {
  return guarded([&] {
    const Study study = read_study(study_file);
    const std::vector<PlannedRun> planned = plan_runs(study, find_wetsim(opt.wetsim));
    if (study.branches && !planned.empty()) check_branches(study, planned.front(), opt);
    if (opt.dry_run_speed > 0) return list_runs(study, planned, opt);
    fs::create_directories(fs::absolute(opt.db).parent_path());
    DriverLock lock(opt.db);
    install_stop_handlers();
    auto store = Store::open(opt.db);
    std::int64_t id = 0;
    int added = 0;
    store->transaction([&] {
      id = store->upsert_study(study.name, study.definition.dump());
      // The study is what its definition expands to now: runs of an older definition (or of
      // an engine whose defaults changed their ids) stay in the store but leave the study.
      store->unlink_all_runs(id);
      // A bisection's expansion gives the chains' templates; its runs are the trials, which
      // the plan registers.
      if (!study.bisection) added = register_runs(*store, id, planned);
    });
    std::vector<std::unique_ptr<AdaptivePlan>> plans;
    if (auto plan = make_adaptive_plan({*store, id, study, find_wetsim(opt.wetsim),
                                        opt.jobs > 0 ? opt.jobs : WorkerPool::usable_cores()})) {
      plans.push_back(std::move(plan));
    }
    std::cerr << fmt::format("wetsweep: study {}: {} {}, {} new\n", study.name, planned.size(),
                             study.bisection ? "bisection chains" : "runs", added);
    return run_session(*store, opt, {id}, study.max_attempts, std::move(plans));
  });
}

int resume(const std::optional<std::string>& study_name, const DriverOptions& opt) {
  return guarded([&] {
    if (!fs::exists(opt.db)) {
      throw wetstore::StoreError(opt.db + ": no such store; launch a study first");
    }
    DriverLock lock(opt.db);
    install_stop_handlers();
    auto store = Store::open(opt.db);
    std::vector<std::int64_t> ids;
    std::vector<std::unique_ptr<AdaptivePlan>> plans;
    int max_attempts = 1;
    for (const std::string& name : store->study_names()) {
      if (study_name && name != *study_name) continue;
      const std::int64_t id = *store->study_id(name);
      ids.push_back(id);
      // The definition as launched: its retry limit and its adaptive plan apply on resume.
      const json def = json::parse(store->study_definition(name));
      max_attempts = std::max(max_attempts, def.value("max_attempts", 3));
      const Study study = study_from_json(def, fmt::format("{} (study {})", opt.db, name));
      if (auto plan = make_adaptive_plan({*store, id, study, find_wetsim(opt.wetsim),
                                          opt.jobs > 0 ? opt.jobs : WorkerPool::usable_cores()})) {
        plans.push_back(std::move(plan));
      }
    }
    if (ids.empty()) {
      throw StudyError(study_name
                           ? fmt::format("{}: no study named {} in {}", opt.db, *study_name, opt.db)
                           : opt.db + ": the store holds no study");
    }
    return run_session(*store, opt, ids, max_attempts, std::move(plans));
  });
}

}  // namespace wetsweep
