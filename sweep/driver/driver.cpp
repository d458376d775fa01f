#include "driver/driver.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "contract/exit_codes.h"
#include "contract/spec_answer.h"
#include "driver/backoff.h"
#include "driver/driver_lock.h"
#include "driver/executor.h"
#include "driver/first_round.h"
#include "driver/ingest.h"
#include "driver/local/worker_pool.h"
#include "driver/progress_view.h"
#include "driver/session.h"
#include "driver/slurm/slurm_executor.h"
#include "driver/work_left.h"
#include "plans/adaptive_plan.h"
#include "plans/bisection_plan.h"
#include "plans/branch_plan.h"
#include "plans/design_step.h"
#include "run_store.h"
#include "study/registration.h"
#include "study/spec_oracle.h"
#include "study/study.h"
#include "study/study_warnings.h"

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
  } catch (const ExecutorError& e) {
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const fs::filesystem_error& e) {  // a run folder that cannot be made or written
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  }
}

// A study as a driver takes it up: its definition, retry limit and backend.
struct DrivenStudy {
  std::int64_t id = 0;
  Study study;
  int max_attempts = 3;
  std::string backend;
  SlurmOptions slurm;
};

// The backend a study runs on now: --backend, else the one it last ran on. Slurm's options are
// the study's "slurm" block (as it ran last, or as its definition says when it comes from
// the local backend or is launched), with the command line's keys on top; they are recorded,
// so that a sync from cron submits the same way.
void choose_backend(Store& store, DrivenStudy& s, const DriverOptions& opt, bool launching) {
  const auto [last, last_options] = store.study_backend(s.id);
  s.backend = opt.backend.empty() ? last : opt.backend;
  json options = json::object();
  if (s.backend == "slurm") {
    options = !launching && last == "slurm" ? json::parse(last_options)
                                            : s.study.definition.value("slurm", json::object());
    const json overrides = json::parse(opt.slurm_overrides);
    options.merge_patch(overrides);  // --slurm-pack K sets pack.cpus, keeping pack's other keys
    s.slurm = read_slurm_options(
        options, overrides.empty() ? s.study.file : s.study.file + " with the command line's");
  }
  store.set_study_backend(s.id, s.backend, options.dump());
}

std::vector<std::unique_ptr<AdaptivePlan>> plans_of(Store& store, const DrivenStudy& s,
                                                    const DriverOptions& opt) {
  std::vector<std::unique_ptr<AdaptivePlan>> plans;
  if (auto plan = make_adaptive_plan({store, s.id, s.study, find_wetsim(opt.wetsim),
                                      opt.jobs > 0 ? opt.jobs : WorkerPool::usable_cores()})) {
    plans.push_back(std::move(plan));
  }
  return plans;
}

// Local workers for the studies; refused while some of their runs are still in Slurm jobs
// (two workers in one run folder would ruin it).
int drive_locally(Store& store, const DriverOptions& opt, const std::vector<DrivenStudy>& all) {
  std::vector<wetstore::RunRecord> on_cluster;
  for (const DrivenStudy& s : all) {
    for (const auto& r : store.runs(s.id, wetstore::RunState::kRunning)) {
      if (!r.job.empty()) on_cluster.push_back(r);
    }
  }
  const std::vector<std::string> queued = runs_still_queued(store.runs_folder(), on_cluster);
  if (!queued.empty()) {
    throw StudyError(fmt::format(
        "{}: {} runs are still in Slurm jobs ({}{}): let them end (wetsweep sync) or scancel "
        "them, then resume with --backend local",
        opt.db, queued.size(), queued.front(), queued.size() > 1 ? ", ..." : ""));
  }
  std::vector<std::int64_t> ids;
  std::vector<std::unique_ptr<AdaptivePlan>> plans;
  int max_attempts = 1;
  for (const DrivenStudy& s : all) {
    ids.push_back(s.id);
    max_attempts = std::max(max_attempts, s.max_attempts);
    for (auto& p : plans_of(store, s, opt)) plans.push_back(std::move(p));
  }
  return run_session(store, opt, ids, max_attempts, std::move(plans), make_local_executor(opt.jobs),
                     false);
}

// Slurm: passes over the studies (what `wetsweep sync` does once), every poll_seconds, until
// every run has ended; or a single pass with detach.
int drive_on_slurm(Store& store, const DriverOptions& opt, const std::vector<DrivenStudy>& all,
                   bool single_pass) {
  const fs::path root = store.runs_folder();
  std::map<std::int64_t, int> answer;  // by study, once it is no longer in progress
  for (;;) {
    for (const DrivenStudy& s : all) {
      if (answer.contains(s.id)) continue;
      const int rc = run_session(store, opt, {s.id}, s.max_attempts, plans_of(store, s, opt),
                                 make_slurm_executor(root, s.slurm), true);
      if (rc == wetcontract::kExitInterrupted) return rc;
      if (rc != kSessionInProgress) answer[s.id] = rc;
    }
    if (answer.size() == all.size()) {
      // Nothing open anywhere in the store: idle pilots need not wait for more work.
      const auto c = store.counts(std::nullopt);
      if (c.at(wetstore::RunState::kPending) + c.at(wetstore::RunState::kRunning) +
              c.at(wetstore::RunState::kInterrupted) ==
          0) {
        close_pool(root);
      }
      break;
    }
    if (single_pass) {
      // Not a silent success: runs wait because the batch system refused; the store keeps the
      // back-off, and the next sync (from cron, say) respects it.
      const std::string waits = describe_waits(store, now_unix());
      if (waits.find("Slurm") != std::string::npos) {
        std::cerr << "wetsweep: " << waits;
        return wetcontract::kExitIo;
      }
      return 0;
    }
    if (stop_requested()) {
      std::cerr << fmt::format(
          "wetsweep: stopped; the Slurm jobs go on. Take them up again with: wetsweep sync --db "
          "{}\n",
          opt.db);
      return wetcontract::kExitInterrupted;
    }
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::milliseconds(static_cast<long long>(opt.poll_seconds * 1e3));
    while (std::chrono::steady_clock::now() < until && !stop_requested()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  int worst = 0;
  for (const auto& [id, rc] : answer) worst = std::max(worst, rc);
  return worst;
}

// What `sync` says of a study after its pass.
void print_summary(Store& store, const DrivenStudy& s) {
  auto c = store.counts(s.id);
  std::cout << fmt::format("wetsweep sync: study {}: {} done, {} running, {} waiting, {} failed\n",
                           s.study.name, c[wetstore::RunState::kDone],
                           c[wetstore::RunState::kRunning],
                           c[wetstore::RunState::kPending] + c[wetstore::RunState::kInterrupted],
                           c[wetstore::RunState::kFailed]);
}

// The line launch and resume end with: what each study came to, or what is left of it and
// how it goes on. An interruption has said so already, with its resume command.
void print_end(Store& store, const std::vector<DrivenStudy>& studies, const DriverOptions& opt,
               int rc) {
  if (rc == wetcontract::kExitInterrupted) return;
  for (const DrivenStudy& s : studies) {
    auto c = store.counts(s.id);
    const int done = c[wetstore::RunState::kDone], failed = c[wetstore::RunState::kFailed];
    const int waiting = c[wetstore::RunState::kPending] + c[wetstore::RunState::kInterrupted];
    const int running = c[wetstore::RunState::kRunning];
    if (waiting + running == 0) {
      std::cerr << fmt::format(
          "wetsweep: study {} is done: {} runs finished{}; its answer: wetsweep --db {} results "
          "{}\n",
          s.study.name, done,
          failed > 0 ? fmt::format(", {} failed (wetsweep status {} says why; resume "
                                   "--retry-failed runs them again)",
                                   failed, s.study.name)
                     : "",
          opt.db, s.study.name);
    } else {
      std::cerr << fmt::format(
          "wetsweep: study {}: {} runs done, {} running, {} waiting, {} failed; it goes on with: "
          "wetsweep --db {} {} {}\n",
          s.study.name, done, running, waiting, failed, opt.db,
          s.backend == "slurm" ? "sync" : "resume", s.study.name);
    }
  }
}

// The studies of a store (or the one named), as their definitions were launched.
std::vector<DrivenStudy> stored_studies(Store& store, const std::optional<std::string>& name,
                                        const DriverOptions& opt) {
  std::vector<DrivenStudy> out;
  for (const std::string& n : store.study_names()) {
    if (name && n != *name) continue;
    DrivenStudy s;
    s.id = *store.study_id(n);
    // The definition as launched: its retry limit and its adaptive plan apply on resume.
    const json def = json::parse(store.study_definition(n));
    s.max_attempts = def.value("max_attempts", 3);
    s.study = study_from_json(def, fmt::format("{} (study {})", opt.db, n));
    s.backend = store.study_backend(s.id).first;
    out.push_back(std::move(s));
  }
  if (out.empty()) {
    throw StudyError(name ? fmt::format("{}: no study named {} in {}", opt.db, *name, opt.db)
                          : opt.db + ": the store holds no study");
  }
  return out;
}

// The runs a launch would register, with their cost and what the store has done of them;
// nothing is written. The rest is timed at the speed given, else the one measured on the
// store's own runs, else by a short wetsim bench. Planned steps are an upper bound (ramps
// that stop at their transition end earlier), so is the time.
int list_runs(const Study& study, const std::vector<PlannedRun>& planned,
              const DriverOptions& opt) {
  std::unique_ptr<Store> store;
  if (fs::exists(opt.db)) store = Store::open(opt.db);
  const fs::path root = store ? fs::path(store->runs_folder()) : fs::path();
  double total = 0, left = 0;
  int done = 0;
  for (const PlannedRun& p : planned) {
    const auto known = store ? store->run(p.run_id) : std::nullopt;
    const double rest = known ? work_left(*known, root) : p.cost;
    const std::string state = known ? wetstore::to_string(known->state) : "new";
    done += known && known->state == wetstore::RunState::kDone;
    std::cout << fmt::format("{} {:>6} disks {:>11} steps  dt {:<7} {:<11} {}\n", p.run_id,
                             p.n_disks, p.planned_steps, p.dt, state, p.point.dump());
    total += p.cost;
    left += rest;
  }
  const int workers = opt.jobs > 0 ? opt.jobs : WorkerPool::usable_cores();
  // The speed each worker would get: measured now, with as many benches at once as workers,
  // under this machine's current load (a bench alone on a loaded machine promised 1.7x what
  // the runs then got); beside it the store's own finished runs, timed under whatever load they
  // met. The time is given from the fastest to the slowest of these.
  std::optional<Speed> speed, now, past;
  if (opt.dry_run_speed > 0) {
    speed = Speed{opt.dry_run_speed, "as given"};
  } else {
    now = benchmark_speed(find_wetsim(opt.wetsim), workers);
    if (store) past = measured_speed(*store, std::nullopt);
    speed = now ? now : past;
    if (now && past && past->particle_steps_per_second < now->particle_steps_per_second) speed = past;
  }
  double fastest = speed ? speed->particle_steps_per_second : 0;
  for (const auto& s : {now, past})
    if (s) fastest = std::max({fastest, s->particle_steps_per_second, s->fastest});
  std::cout << fmt::format("study {}: {} runs, {}; at most {:.3g} of {:.3g} particle-steps left",
                           study.name, planned.size(),
                           store ? fmt::format("{} of them done in {}", done, opt.db)
                                 : fmt::format("none run yet (no store at {})", opt.db),
                           left, total);
  if (opt.dry_run_speed > 0) {
    std::cout << fmt::format("; at {:.3g} particle-steps/s per worker (as given) on {} workers: "
                             "at most {}",
                             opt.dry_run_speed, workers,
                             format_duration(left / (opt.dry_run_speed * workers)));
  } else if (speed) {
    std::string speeds;
    if (now)
      speeds = fmt::format("{:.3g}{} particle-steps/s from {}", now->particle_steps_per_second,
                           now->fastest > now->particle_steps_per_second
                               ? fmt::format(" to {:.3g}", now->fastest)
                               : "",
                           now->source);
    if (past)
      speeds += fmt::format("{}{:.3g} {}", speeds.empty() ? "" : ", ",
                            past->particle_steps_per_second, past->source);
    const std::string quick = format_duration(left / (fastest * workers)),
                      slow = format_duration(left / (speed->particle_steps_per_second * workers));
    std::cout << fmt::format(
        "; per worker {}; on {} workers: {} (all planned steps, so at most: ramps that stop at "
        "their transition and trials that arrest end sooner)",
        speeds, workers, quick == slow ? slow : quick + " to " + slow);
  } else {
    std::cout << "; no speed to time them at (give --dry-run SPEED)";
  }
  std::cout << (study.bisection ? " (one line per chain; its first round as launch runs it is "
                                   "below)"
                : study.branches  ? fmt::format(" (the parents only; their {} branches each come "
                                                "on top)",
                                                study.branches->count)
                                  : std::string())
            << "\n";
  if (study.bisection && !planned.empty()) {
    const std::vector<FirstRoundTrial> first = first_round(study, find_wetsim(opt.wetsim), workers);
    std::cout << fmt::format("{} first: {} trials, as launch would register them in a store "
                             "that has not begun the study:\n",
                             study.design ? "the design runs" : "round 0 runs", first.size());
    for (const FirstRoundTrial& t : first)
      std::cout << fmt::format("  {} seed {:<4} F_e {:<10.6g} {}\n", t.run_id, t.seed, t.F_e,
                               t.point_json);
  }
  if (study.design && !planned.empty()) {
    // The design's rule (plans/design_step.h): one trial per packing; N is fixed fix_after
    // settled trials after the first overlap of verdicts, at least min_seeds packings a point,
    // at most its pool of seeds (one line above per packing), and the budget stops it earlier.
    const DesignOptions& d = *study.design;
    std::cout << fmt::format(
        "design: one trial per packing; it fixes N {} trials after the first overlap of arrested "
        "and fluid verdicts and stops there, after at least {} packings a point and at most the "
        "{} of its seed pool{}: at most {} trials, {:.3g} particle-steps{}; the first overlap "
        "came after 15.8 trials on average in 100 synthetic studies at sigma 1 % "
        "(studies/fs_estimate/NOTES.md)\n",
        DesignSettings{}.fix_after, d.min_seeds, planned.size(),
        d.budget_tau > 0 ? fmt::format(", or once {:g} worker-tau a point are spent", d.budget_tau)
                         : "",
        planned.size(), total,
        speed ? fmt::format(", at most {} on {} workers",
                            format_duration(total / (speed->particle_steps_per_second * workers)),
                            workers)
              : std::string());
  }
  if (study.bisection && !study.design && !planned.empty()) {
    // The rounds as the plan will run them: round 0 both ends and k cuts per chain (k as
    // launch chooses it for these workers), then rounds of k trials each cutting the bracket
    // into k + 1 parts until it is within the tolerance.
    const int chosen = study.bisection->trials_per_round;
    const int k =
        chosen > 0 ? chosen : std::clamp(workers / std::max<int>(1, planned.size()), 1, 4);
    long long first = 0, later = 0;
    int rounds = 0;
    double cost = 0;
    for (const PlannedRun& p : planned) {
      const BisectionSettings& b = p.bisection ? *p.bisection : *study.bisection;
      const long long n0 = static_cast<long long>(first_trials(b.low, b.high, b.tolerance, k).size());
      const int r = std::max(
          0, static_cast<int>(std::ceil(std::log((b.high - b.low) / b.tolerance) / std::log(k + 1.0) -
                                        1e-9)) -
                 1);
      first += n0;
      later += static_cast<long long>(k) * r;
      rounds = std::max(rounds, r);
      cost += p.cost * static_cast<double>(n0 + static_cast<long long>(k) * r);
    }
    std::cout << fmt::format(
        "bisection: {} chains; round 0 runs {} trials ({} per chain: both ends and {} cut{}), "
        "then about {} more round{} of {} trial{} per chain (log_{} of range / tolerance): "
        "about {} trials, at most {:.3g} particle-steps{}; fluid trials below an arrest may "
        "be extended on top\n",
        planned.size(), first, first / static_cast<long long>(planned.size()), k, k > 1 ? "s" : "",
        rounds, rounds == 1 ? "" : "s", k, k > 1 ? "s" : "", k + 1, first + later, cost,
        speed ? fmt::format(", at most {} on {} workers",
                            format_duration(cost / (speed->particle_steps_per_second * workers)),
                            workers)
              : std::string());
  }
  return 0;
}

// The branches' forcing is checked before anything runs, on a branch of the first parent:
// wetsim's verdict, reported at branches.forcing, and it must ramp up.
void check_branches(const Study& study, const PlannedRun& parent, const DriverOptions& opt) {
  const PlannedRun b =
      plan_specs({branch_spec(parent.canonical(), parent.run_id, *study.branches, 0)}, {parent.point},
                 find_wetsim(opt.wetsim), fmt::format("study {}: branches", study.file))
          .front();
  for (const wetcontract::StageAnswer& st : b.stages) {
    if (st.kind == wetcontract::kStageRampUp) return;
  }
  throw StudyError(
      fmt::format("study {}: branches.forcing: needs a ramp up (stop > start)", study.file));
}

}  // namespace

int launch(const std::string& study_file, const DriverOptions& opt) {
  return guarded([&] {
    const Study study = read_study(study_file);
    for (const std::string& w : study_warnings(study)) std::cerr << "wetsweep: warning: " << w << "\n";
    std::vector<PlannedRun> planned = plan_runs(study, find_wetsim(opt.wetsim));
    if (study.branches && !planned.empty()) check_branches(study, planned.front(), opt);
    // What the launch would meet first, and so the dry run too: a store it cannot write.
    if (const std::string why = store_folder_problem(opt.db); !why.empty()) throw LockError(why);
    if (opt.dry_run) return list_runs(study, planned, opt);
    fs::create_directories(fs::absolute(opt.db).parent_path());
    DriverLock lock(opt.db);
    install_stop_handlers();
    auto store = Store::open(opt.db);
    if (!opt.runs_folder.empty()) store->set_runs_folder(opt.runs_folder);
    fs::create_directories(store->runs_folder());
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
    DrivenStudy s{id, study, study.max_attempts, "", {}};
    choose_backend(*store, s, opt, true);
    std::cerr << fmt::format("wetsweep: study {}: {} {}, {} new\n", study.name, planned.size(),
                             study.bisection ? "bisection chains" : "runs", added);
    // Registered: the store holds them now. Each plan holds its canonical spec's text, which a
    // study of 10^5 runs would otherwise keep through the whole session.
    std::vector<PlannedRun>().swap(planned);
    if (opt.register_only) {
      // An adaptive study's runs are what its plan registers: its first round (a bisection's
      // round 0, the design's first packings) is registered now, so that status shows it and
      // resume runs it; later rounds follow from the results.
      const auto plans = plans_of(*store, s, opt);
      for (const auto& p : plans) {
        p->advance();
        if (const std::string news = p->news(); !news.empty()) std::cerr << news << "\n";
      }
      std::cerr << fmt::format("wetsweep: study {} registered: {} runs{}; run it with: wetsweep "
                               "--db {} resume {}\n",
                               study.name, store->runs(id).size(),
                               plans.empty() ? "" : " (the first round; later rounds as results come)",
                               opt.db, study.name);
      return 0;
    }
    const int rc = s.backend == "slurm" ? drive_on_slurm(*store, opt, {s}, opt.detach)
                                        : drive_locally(*store, opt, {s});
    print_end(*store, {s}, opt, rc);
    return rc;
  });
}

int resume(const std::optional<std::string>& study_name, const DriverOptions& opt) {
  return guarded([&] {
    if (!fs::exists(opt.db)) {
      throw StudyError(opt.db + ": no such store; launch a study first");
    }
    DriverLock lock(opt.db);
    install_stop_handlers();
    auto store = Store::open(opt.db);
    if (!opt.runs_folder.empty()) store->set_runs_folder(opt.runs_folder);
    std::vector<DrivenStudy> studies = stored_studies(*store, study_name, opt);
    std::set<std::string> backends;
    for (const DrivenStudy& s : studies) {
      backends.insert(opt.backend.empty() ? s.backend : opt.backend);
    }
    if (backends.size() > 1) {
      throw StudyError(fmt::format(
          "{}: its studies ran on different backends (local and slurm): resume one study at a "
          "time, or choose one with --backend",
          opt.db));
    }
    for (DrivenStudy& s : studies) choose_backend(*store, s, opt, false);
    const int rc = studies.front().backend == "slurm"
                       ? drive_on_slurm(*store, opt, studies, opt.detach)
                       : drive_locally(*store, opt, studies);
    print_end(*store, studies, opt, rc);
    return rc;
  });
}

int sync(const std::optional<std::string>& study_name, const DriverOptions& opt) {
  return guarded([&] {
    if (!fs::exists(opt.db)) {
      throw StudyError(opt.db + ": no such store; launch a study first");
    }
    std::optional<DriverLock> lock;
    try {
      lock.emplace(opt.db);
    } catch (const LockError& e) {
      // A driver that waits on its jobs syncs by itself (cron meets it often).
      std::cout << fmt::format("wetsweep sync: nothing to do: {}\n", e.what());
      return 0;
    }
    install_stop_handlers();
    auto store = Store::open(opt.db);
    if (!opt.runs_folder.empty()) store->set_runs_folder(opt.runs_folder);
    std::vector<DrivenStudy> studies;
    for (DrivenStudy& s : stored_studies(*store, study_name, opt)) {
      if (s.backend == "slurm") {
        choose_backend(*store, s, opt, false);
        studies.push_back(std::move(s));
      } else if (study_name) {
        throw StudyError(fmt::format(
            "{}: study {} runs on the local backend; sync moves Slurm studies (use wetsweep "
            "resume, or resume --backend slurm to move it to Slurm)",
            opt.db, *study_name));
      }
    }
    if (studies.empty()) {
      std::cout << fmt::format("wetsweep sync: {} holds no study on Slurm\n", opt.db);
      return 0;
    }
    const int rc = drive_on_slurm(*store, opt, studies, true);
    for (const DrivenStudy& s : studies) print_summary(*store, s);
    if (rc == wetcontract::kExitInterrupted || rc == wetcontract::kExitIo) return rc;
    for (const DrivenStudy& s : studies) {
      if (store->counts(s.id)[wetstore::RunState::kFailed] > 0) return 1;
    }
    return 0;
  });
}

}  // namespace wetsweep
