#include "driver/session.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>

#include "common/run_label.h"
#include "contract/exit_codes.h"
#include "contract/run_folder_files.h"
#include "driver/backoff.h"
#include "driver/driver_lock.h"
#include "driver/executor.h"
#include "driver/ingest.h"
#include "driver/notifier.h"
#include "driver/orphans.h"
#include "driver/progress_view.h"
#include "driver/work_left.h"
#include "study/spec_oracle.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using wetstore::RunRecord;
using wetstore::RunState;
using wetstore::Store;
using namespace wetcontract;  // the run folder's files, wetsim's exit codes

std::atomic<int> g_stop{0};
void on_stop(int sig) { g_stop.store(sig); }

// The worker for a run: a resume from its checkpoint if there is one, else a fresh start
// (clearing what an attempt that died before its first checkpoint left). Both command lines
// go with it: a batch script chooses again when its allocation starts.
// A continuation (an extended bisection trial) goes on from its source run's folder; wetsim
// starts from the beginning by itself if that folder's continuation state is gone.
WorkerStart worker_for(const std::string& wetsim, const RunRecord& run, const fs::path& dir,
                       const Store& store, const fs::path& root, int slots) {
  WorkerStart w;
  w.run_id = run.run_id;
  w.dir = dir.string();
  w.slots = slots;
  w.resume_argv = {wetsim, "run", "--resume", dir.string(), "--quiet"};
  w.resume_now = has_checkpoint(dir);
  if (!w.resume_now) {
    for (const char* f : {kSpecFile, kRunFile, kRunFileTmp, kProgressFile, kRequestFile}) {
      fs::remove(dir / f);
    }
  }
  fs::create_directories(dir);
  // request.json stays beside the checkpoints: a batch script may need the fresh start.
  if (!fs::exists(dir / kRequestFile)) std::ofstream(dir / kRequestFile) << run.spec_json << "\n";
  w.fresh_argv = {wetsim, "run", (dir / kRequestFile).string(), "--out", dir.string(), "--quiet"};
  if (const auto c = store.continuation(run.run_id)) {
    w.fresh_argv.push_back("--continue-from");
    w.fresh_argv.push_back((root / c->source_run_id).string());
  }
  // Runs of one preparation (the trials of a seed) share its packing, prepared once; wetsim
  // decides which runs have such a preparation (protocol I or II) and ignores it for others.
  w.fresh_argv.push_back("--prepared-dir");
  w.fresh_argv.push_back((root / kPreparedFolder).string());
  return w;
}

// A run with numerics.threads = t takes t cores of the pool (all of them if it has fewer).
int threads_of(const RunRecord& run) { return std::max(1, run.threads); }

class Session {
 public:
  Session(Store& store, const DriverOptions& opt, std::vector<std::int64_t> studies,
          int max_attempts, std::vector<std::unique_ptr<AdaptivePlan>> plans,
          std::unique_ptr<Executor> executor, bool once)
      : plans_(std::move(plans)),
        store_(store),
        opt_(opt),
        wetsim_(find_wetsim(opt.wetsim)),
        studies_(std::move(studies)),
        max_attempts_(max_attempts),
        executor_(std::move(executor)),
        once_(once),
        root_(store.runs_folder()) {}

  int run() {
    std::map<std::string, RunRecord> running;  // by run id
    // A batch system that refused: this pass asks nothing of it before the time set.
    const double now = now_unix();
    if (executor_->outlives_driver()) {
      if (backing_off(store_, BackoffFrom::kQueue, now)) return kSessionInProgress;
      submit_wait_until_ =
          read_backoff(store_, BackoffFrom::kSubmit).value_or(Backoff{}).next_try;
    }
    try {
      reattach(running);
    } catch (const ExecutorError& e) {
      if (!executor_->outlives_driver()) throw;
      queue_refused(e.what());
      return kSessionInProgress;
    }
    stop_orphans(store_, host_name(), root_, running);
    ProgressView view(opt_.live && !once_, std::cerr, studies_);
    // The plans first: a relaunch unlinked every run, and they link their trials and branches
    // again, failed ones included, so that --retry-failed finds them.
    advance_plans(view);
    if (opt_.retry_failed) {
      reset_failed();
      advance_plans(view);
    }
    std::deque<RunRecord> queue = todo(running);
    if (!once_) {
      view.log(fmt::format("wetsweep: {} runs to do on {} (store {})", queue.size(),
                           executor_->describe(), store_.path()));
    }
    bool stopping = false;
    Notifier notify(store_, opt_, studies_);
    // How long to wait between looks at the workers: 2 ms after a turn in which one ended,
    // doubling up to 100 ms while none does. Short runs (a bisection trial of a second, a
    // fake worker) are booked as fast as they end; long ones cost a look every 100 ms.
    std::chrono::milliseconds pause(2);
    auto last_refresh = std::chrono::steady_clock::now();
    for (;;) {
      if (g_stop.load() != 0 && !stopping) {
        stopping = true;
        if (executor_->outlives_driver()) break;  // its jobs go on without us
        view.log(
            fmt::format("wetsweep: stopping: asking {} workers to checkpoint", running.size()));
        executor_->stop_all();
      }
      std::vector<WorkerEnd> ended;
      try {
        ended = executor_->poll();
        if (queue_refusals_) {
          clear_backoff(store_, BackoffFrom::kQueue);
          queue_refusals_ = false;
        }
      } catch (const ExecutorError& e) {
        if (!executor_->outlives_driver()) throw;
        queue_refused(e.what());  // its jobs go on; the next pass books their ends
        break;
      }
      for (const WorkerEnd& e : ended) {
        const RunRecord r = running.at(e.run_id);
        running.erase(e.run_id);
        if (const auto again = finished(r, e, stopping, view)) queue.insert(queue.begin(), *again);
      }
      if (!ended.empty()) {  // only when results may have come in
        // The point summaries cost a pass over the study's results: at most every 2 s (they
        // are the plans' and the status line's, and are refreshed again at the end).
        if (!plans_.empty() || std::chrono::steady_clock::now() - last_refresh > kRefreshEvery) {
          refresh_points();
          last_refresh = std::chrono::steady_clock::now();
        }
        if (!plans_.empty() && !stopping) {
          // The results may call for new runs (the next bisection round, branches of a
          // parent that solidified): the store is the queue.
          advance_plans(view);
          queue = todo(running);
        }
        if (!stopping) notify.after_ends(view);  // after the plans: a study is done when they are
      }
      notify.idle(running.size(), view);
      if (!stopping) start_ready(queue, running, view);
      if (once_ || ((stopping || queue.empty()) && running.empty())) break;
      view.update(store_, running, root_);
      pause = ended.empty() ? std::min(pause * 2, std::chrono::milliseconds(100))
                            : std::chrono::milliseconds(2);
      std::this_thread::sleep_for(pause);
    }
    view.done();
    refresh_points();
    if (stopping) {
      std::cerr << (executor_->outlives_driver()
                        ? fmt::format("wetsweep: stopped; {} runs go on in their Slurm jobs. "
                                      "Take them up again with: wetsweep sync --db {}\n",
                                      running.size(), store_.path())
                        : fmt::format("wetsweep: interrupted; every run kept its checkpoint. "
                                      "Resume with: wetsweep resume --db {}\n",
                                      store_.path()));
      return kExitInterrupted;  // wetsweep's own exit says the same as wetsim's
    }
    int failed = 0, open = 0;
    for (const auto id : studies_) {
      auto counts = store_.counts(id);
      failed += counts[RunState::kFailed];
      open +=
          counts[RunState::kPending] + counts[RunState::kRunning] + counts[RunState::kInterrupted];
    }
    if (open > 0) return kSessionInProgress;  // a single pass (sync) left work in flight
    return failed > 0 ? 1 : 0;
  }

 private:
  // The workers an executor whose jobs outlive the driver still runs (or ran while no
  // driver watched): the session watches them again; one the store did not know yet (its
  // driver was killed right after submitting it) is recorded now.
  void reattach(std::map<std::string, RunRecord>& running) {
    std::vector<RunRecord> in_store;
    for (const RunRecord& r : store_.runs(std::nullopt, RunState::kRunning)) {
      if (!r.job.empty()) in_store.push_back(r);
    }
    for (const WorkerPlace& p : executor_->reattach(in_store)) {
      auto r = store_.run(p.run_id);
      if (!r) continue;  // a run of another store's folder layout: not ours
      if (r->state != RunState::kRunning || r->job != p.job) {
        store_.mark_running(p.run_id, p.host, p.pid, now_unix(), p.job);
        r = store_.run(p.run_id);
      }
      running[p.run_id] = *r;
    }
  }

  // Starts what the queue's front allows: a batch of runs, as many as there are free slots
  // and room in the batch system's queue. Runs it could not start go back to the front.
  void start_ready(std::deque<RunRecord>& queue, std::map<std::string, RunRecord>& running,
                   ProgressView& view) {
    if (queue.empty() || now_unix() < submit_wait_until_) return;  // backing off
    int room = 0;
    try {
      room = executor_->room();
    } catch (const ExecutorError& e) {
      if (!executor_->outlives_driver()) throw;
      queue_refused(e.what());
      return;
    }
    std::vector<WorkerStart> batch;
    std::map<std::string, RunRecord> starting;
    std::vector<RunRecord> order;  // the batch's runs as they left the queue
    int taken = 0;
    while (!queue.empty() && static_cast<int>(batch.size()) < room) {
      const int slots = std::min(threads_of(queue.front()), executor_->capacity());
      if (executor_->free_slots() - taken < slots) break;  // the front run waits for its cores
      RunRecord r = std::move(queue.front());
      queue.pop_front();
      const fs::path dir = root_ / r.run_id;
      if (fs::exists(dir / kResultFile)) {  // finished while no driver watched
        ingest(store_, r, dir);
        continue;
      }
      // The worker asks for all its threads' cores: a pool with fewer leaves it unpinned.
      batch.push_back(worker_for(wetsim_, r, dir, store_, root_, threads_of(r)));
      if (executor_->outlives_driver()) batch.back().expected_seconds = expected_seconds(r);
      starting[r.run_id] = r;
      order.push_back(r);
      taken += slots;
    }
    if (executor_->outlives_driver()) {
      note_held(store_, queue.empty() || static_cast<int>(batch.size()) < room
                            ? ""
                            : fmt::format("{} runs wait for room in the queue: {}", queue.size(),
                                          executor_->room_limit()));
    }
    if (batch.empty()) return;
    const Started started = executor_->start(batch);
    for (const WorkerPlace& place : started.places) {
      store_.mark_running(place.run_id, place.host, place.pid, now_unix(), place.job);
      RunRecord r = starting.at(place.run_id);
      r.attempts += 1;
      r.job = place.job;
      view.log(
          fmt::format("wetsweep: started {} (attempt {}, {})", describe(r), r.attempts,
                      place.job.empty() ? fmt::format("pid {}", place.pid) : "job " + place.job));
      running[place.run_id] = r;
    }
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      if (!running.contains(it->run_id)) queue.push_front(*it);
    }
    if (!started.error.empty()) throw ExecutorError(started.error);
    if (!started.refused.empty()) {
      const Backoff b = note_refusal(store_, BackoffFrom::kSubmit, started.refused, now_unix(),
                                     opt_.backoff_first_seconds, opt_.backoff_max_seconds);
      submit_wait_until_ = b.next_try;
      view.log(fmt::format("wetsweep: {} run(s) not submitted ({} refusal{} in a row): {}; "
                           "trying again in {:.3g} s",
                           queue.size(), b.refusals, b.refusals == 1 ? "" : "s", started.refused,
                           b.next_try - now_unix()));
    } else if (submit_wait_until_ > 0) {
      clear_backoff(store_, BackoffFrom::kSubmit);  // the batch system takes jobs again
      submit_wait_until_ = 0;
    }
  }

  // How long a run is expected to take at the store's measured speed (-1: no speed measured
  // yet): a pilot starts it only if it ends before its allocation's warning.
  double expected_seconds(const RunRecord& r) {
    if (!speed_) speed_ = measured_speed(store_, std::nullopt).value_or(Speed{});
    if (speed_->particle_steps_per_second <= 0) return -1;
    return work_left(r, root_) / speed_->particle_steps_per_second;
  }

  // The batch system's queue could not be read: ask again after the back-off.
  void queue_refused(const std::string& why) {
    const Backoff b = note_refusal(store_, BackoffFrom::kQueue, why, now_unix(),
                                   opt_.backoff_first_seconds, opt_.backoff_max_seconds);
    queue_refusals_ = true;
    std::cerr << fmt::format(
        "wetsweep: cannot read the batch system's queue ({} time{} in a row): {}; its jobs go "
        "on, and the driver looks again in {:.3g} s\n",
        b.refusals, b.refusals == 1 ? "" : "s", why, b.next_try - now_unix());
  }

  // A failed run's folder holds the failure (result.json) and maybe checkpoints of the state
  // that went wrong: clear it all, so the run starts from its preparation again.
  void reset_failed() {
    for (const auto id : studies_) {
      for (const RunRecord& r : store_.runs(id, RunState::kFailed)) {
        const fs::path dir = root_ / r.run_id;
        for (const char* f : kCheckpointFiles) fs::remove(dir / f);
        for (const char* f : {kResultFile, kRunFile, kProgressFile, kSpecFile}) {
          fs::remove(dir / f);
        }
        store_.mark_state(r.run_id, RunState::kPending, "", 0, 0, 0, now_unix());
        std::cerr << fmt::format("wetsweep: {} will start again (it failed: {})\n", r.run_id,
                                 r.error.substr(0, 120));
      }
      // A bisection chain that failed with a trial goes on once the trial has run again (one
      // that failed for want of a bracket fails again at its next look).
      for (wetstore::BisectionChain c : store_.chains(id)) {
        if (c.state != wetstore::ChainState::kFailed) continue;
        c.state = wetstore::ChainState::kOpen;
        c.note.clear();
        store_.upsert_chain(id, c);
      }
    }
  }

  void advance_plans(ProgressView& view) {
    for (auto& p : plans_) {
      p->advance();
      const std::string news = p->news();
      if (!news.empty()) view.log(news);
    }
    if (!plans_.empty()) refresh_points();  // closed chains give their points an F_s
  }

  std::deque<RunRecord> todo(const std::map<std::string, RunRecord>& running) const {
    std::map<std::string, RunRecord> all;
    for (const auto id : studies_) {
      for (const RunRecord& r : store_.runs(id)) {
        const bool waiting = r.state == RunState::kPending || r.state == RunState::kInterrupted;
        if (waiting && !running.contains(r.run_id)) all[r.run_id] = r;
      }
    }
    std::deque<RunRecord> q;
    for (auto& [id, r] : all) q.push_back(r);
    std::sort(q.begin(), q.end(), [](const RunRecord& a, const RunRecord& b) {
      return a.cost != b.cost ? a.cost > b.cost : a.run_id < b.run_id;
    });
    return q;
  }

  static std::string describe(const RunRecord& r) { return run_label(r); }

  // Books a worker's end; returns the run if it should be started again.
  std::optional<RunRecord> finished(const RunRecord& r, const WorkerEnd& e, bool stopping,
                                    ProgressView& view) {
    const fs::path dir = root_ / r.run_id;
    const double t = now_unix();
    if (!e.host.empty()) store_.place_attempt(r.run_id, e.host, e.job);  // a pilot's run
    if (const std::string build = attempt_build(dir, r.started_at); !build.empty())
      store_.record_attempt_build(r.run_id, build);
    if (e.lost) {  // no exit status: judge by the folder
      if (fs::exists(dir / kResultFile)) {
        ingest(store_, r, dir);
        return std::nullopt;
      }
      const std::string why = e.job.empty() ? "worker exit status lost"
                                            : fmt::format("no record of how job {} ended", e.job);
      const std::int64_t step = checkpoint_step(dir);
      // As for an end the cluster imposed: only an attempt without a newer checkpoint counts,
      // so that a run killed again and again (out of memory, say) with no record stops.
      if (step <= r.last_checkpoint_step && r.attempts >= max_attempts_) {
        store_.mark_state(r.run_id, RunState::kFailed,
                          fmt::format("{}, and no newer checkpoint after {} attempts "
                                      "(max_attempts {})",
                                      why, r.attempts, max_attempts_),
                          -1, step, 0, t);
        view.log(fmt::format("wetsweep: FAILED {}: {} (no progress)", describe(r), why));
        return std::nullopt;
      }
      store_.mark_state(r.run_id, RunState::kInterrupted, why, -1, step, 0, t);
      return stopping ? std::nullopt : store_.run(r.run_id);
    }
    // Before the exit code: a task cancelled while it waited in the queue "exits" 0.
    if (!e.cluster_end.empty()) return ended_by_cluster(r, e, checkpoint_step(dir), view);
    if (!e.signaled && e.code == kExitOk) {
      ingest(store_, r, dir);
      const auto result = store_.result(r.run_id);
      const std::string found = result ? outcome_label(*result) : "";
      view.log(fmt::format("wetsweep: finished {}{}", describe(r), found.empty() ? "" : ": " + found));
      return std::nullopt;
    }
    const std::int64_t step = checkpoint_step(dir);
    if (!e.signaled && e.code == kExitInterrupted) {
      store_.mark_state(r.run_id, RunState::kInterrupted, "", kExitInterrupted, step, 0, t);
      if (stopping) return std::nullopt;
      view.log(
          fmt::format("wetsweep: {} was interrupted from outside; starting it again", describe(r)));
      return r;
    }
    const std::string why = e.signaled ? fmt::format("worker killed by signal {}", e.code)
                                       : fmt::format("worker exited with status {}", e.code);
    const bool deterministic = !e.signaled && exit_is_deterministic(e.code);
    if (deterministic || r.attempts >= max_attempts_) {
      // Instability and bad input would fail the same way again: no blind retry.
      std::string error = fmt::format("{}: {}", why, log_tail(dir / kWorkerLog));
      if (fs::exists(dir / kResultFile)) {
        ingest(store_, r, dir);  // a failure result.json carries the engine's own message
      } else {
        store_.mark_state(r.run_id, RunState::kFailed, error, e.signaled ? -e.code : e.code, 0, 0,
                          t);
      }
      view.log(
          fmt::format("wetsweep: FAILED {} after {} attempt(s): {}", describe(r), r.attempts, why));
      return std::nullopt;
    }
    store_.mark_state(r.run_id, RunState::kInterrupted,
                      fmt::format("attempt {} ended: {}", r.attempts, why),
                      e.signaled ? -e.code : e.code, step, 0, t);
    view.log(fmt::format("wetsweep: {} ({}); retrying from its last checkpoint", describe(r), why));
    return store_.run(r.run_id);
  }

  // The batch system ended the job (scancel, time limit, node failure, preemption): not the
  // run's fault, so it goes on from its checkpoint. Only an attempt that left no newer
  // checkpoint counts against the retry limit, so that a run the cluster keeps killing
  // before it can checkpoint stops at last.
  std::optional<RunRecord> ended_by_cluster(const RunRecord& r, const WorkerEnd& e,
                                            std::int64_t step, ProgressView& view) {
    const fs::path dir = root_ / r.run_id;
    if (fs::exists(dir / kResultFile)) {  // it had finished when the cluster ended the job
      ingest(store_, r, dir);
      return std::nullopt;
    }
    const std::string why = fmt::format("Slurm job {} ended {}", e.job, e.cluster_end);
    const bool progressed = step > r.last_checkpoint_step;
    if (!progressed && r.attempts >= max_attempts_) {
      store_.mark_state(r.run_id, RunState::kFailed,
                        fmt::format("{}, and no newer checkpoint after {} attempts "
                                    "(max_attempts {})",
                                    why, r.attempts, max_attempts_),
                        e.code, step, 0, now_unix());
      view.log(fmt::format("wetsweep: FAILED {}: {} (no progress)", describe(r), why));
      return std::nullopt;
    }
    store_.mark_state(r.run_id, RunState::kInterrupted, why, e.code, step, 0, now_unix());
    view.log(fmt::format("wetsweep: {} ({}); going on from its checkpoint at step {}", describe(r),
                         why, step));
    return store_.run(r.run_id);
  }

  static constexpr std::chrono::seconds kRefreshEvery{2};

  void refresh_points() {
    for (const auto id : studies_) store_.refresh_points(id);
  }

  std::vector<std::unique_ptr<AdaptivePlan>> plans_;
  Store& store_;
  DriverOptions opt_;
  std::string wetsim_;
  std::vector<std::int64_t> studies_;
  int max_attempts_;
  std::unique_ptr<Executor> executor_;  // where the workers run
  bool once_;                           // one pass: book the ends, start what is ready, return
  fs::path root_;
  std::optional<Speed> speed_;   // the store's measured speed, read once a session
  double submit_wait_until_ = 0;  // backing off from a refusing sbatch until then (unix s)
  bool queue_refusals_ = true;    // a queue back-off may be on record: clear it once polled
};

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A mask inherited from the launching process must not hide Ctrl-C or SIGTERM.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGCHLD);
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
}

bool stop_requested() { return g_stop.load() != 0; }

int run_session(Store& store, const DriverOptions& opt, std::vector<std::int64_t> studies,
                int max_attempts, std::vector<std::unique_ptr<AdaptivePlan>> plans,
                std::unique_ptr<Executor> executor, bool once) {
  Session session(store, opt, std::move(studies), max_attempts, std::move(plans),
                  std::move(executor), once);
  return session.run();
}

}  // namespace wetsweep
