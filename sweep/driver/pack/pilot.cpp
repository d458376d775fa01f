#include "driver/pack/pilot.h"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <thread>

#include "contract/run_folder_files.h"
#include "driver/driver_lock.h"
#include "driver/executor.h"
#include "driver/ingest.h"
#include "driver/pack/pack_pool.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using namespace wetcontract;

std::atomic<int> g_signal{0};
void on_signal(int sig) { g_signal.store(sig); }

void install_pilot_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  for (const int sig : {SIGUSR1, SIGTERM, SIGINT}) sigaction(sig, &sa, nullptr);
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

constexpr double kRecordEvery = 30;  // seconds between the pilot record's updates

class Pilot {
 public:
  explicit Pilot(const PilotOptions& o)
      : o_(o),
        pool_(o.pool),
        executor_(make_local_executor(o.cpus, true)),
        start_(now_unix()) {
    const std::string job = env_or("SLURM_JOB_ID", fmt::format("local-{}", ::getpid()));
    record_.job = job;
    record_.pilot = job + "." + env_or("SLURM_PROCID", "0");
    record_.host = host_name();
    record_.cpus = executor_->capacity();
    record_.started_at = start_;
    warning_at_ = o.walltime_seconds > 0 ? start_ + o.walltime_seconds - o.signal_seconds : 1e300;
  }

  int run() {
    say(fmt::format("pilot {} on {}: {} CPUs, {}", record_.pilot, record_.host, record_.cpus,
                    o_.walltime_seconds > 0
                        ? fmt::format("the warning expected {:.0f} s from now",
                                      warning_at_ - start_)
                        : std::string("no time limit known")));
    write_record();
    double idle_since = start_, last_record = start_, last_scan = 0;
    for (;;) {
      if (const int sig = g_signal.load(); sig != 0) {
        stop_all(sig);
        break;
      }
      const bool ended = book_ends();
      const double now = now_unix();
      if (executor_->free_slots() > 0 && (ended || now - last_scan >= 1.0)) {
        start_what_fits(now);
        last_scan = now;
      }
      if (running_.empty()) {
        if (now - idle_since >= o_.idle_seconds) {
          record_.why_ended = fmt::format("nothing it could start for {:.0f} s", o_.idle_seconds);
          break;
        }
        if (pool_.closed()) {  // after the scan above: nothing it can start is left
          record_.why_ended = "the driver has no more work";
          break;
        }
      } else {
        idle_since = now;
      }
      if (now - last_record >= kRecordEvery) {
        write_record();
        last_record = now;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(running_.empty() ? 200 : 50));
    }
    record_.ended_at = now_unix();
    write_record();
    say(fmt::format("pilot {} ends: {}; {} runs started, {:.1f} of {:.1f} core-seconds used",
                    record_.pilot, record_.why_ended, record_.runs_started,
                    record_.busy_core_seconds,
                    record_.cpus * (*record_.ended_at - record_.started_at)));
    return 0;
  }

 private:
  struct Running {
    PoolTask task;
    double started_at = 0;
  };

  void say(const std::string& line) { std::cerr << "wetsweep: " << line << std::endl; }

  void write_record() {
    record_.updated_at = now_unix();
    try {
      pool_.record_pilot(record_);
    } catch (const std::exception& e) {
      say(fmt::format("cannot write the pilot record: {}", e.what()));  // efficiency only
    }
  }

  // Ready runs in the driver's order, as many as fit the free CPUs and the time left.
  void start_what_fits(double now) {
    for (const std::string& file : pool_.ready_files()) {
      if (executor_->free_slots() == 0 || g_signal.load() != 0) return;
      const auto task = pool_.read_ready(file);
      if (!task) continue;
      const int slots = std::min(task->worker.slots, executor_->capacity());
      if (slots > executor_->free_slots()) continue;
      const double left = warning_at_ - now;
      const PilotChoice choice =
          choose_for_time_left(task->expected_seconds, left, o_.start_late);
      const std::string& id = task->worker.run_id;
      if (choice == PilotChoice::kLeave) {
        if (left_.insert(id).second) {
          say(fmt::format("leaving run {} for the next allocation: it needs about {:.0f} s, and "
                          "the warning comes in {:.0f} s",
                          id, task->expected_seconds, left));
        }
        continue;
      }
      if (!pool_.claim(*task, record_.pilot)) continue;  // another pilot took it
      WorkerStart w = task->worker;  // slots = its threads: an allocation with fewer CPUs leaves it unpinned
      const fs::path dir = w.dir;
      w.resume_now = has_checkpoint(dir);
      if (!w.resume_now) {
        // No checkpoint: what an attempt left before its first one is of no use.
        for (const char* f : {kSpecFile, kRunFile, kRunFileTmp, kProgressFile}) {
          std::error_code ec;
          fs::remove(dir / f, ec);
        }
      }
      try {
        executor_->start({w});
      } catch (const std::exception& e) {
        say(fmt::format("cannot start run {}: {}; it goes back to the pool", id, e.what()));
        pool_.unclaim(*task, record_.pilot);
        continue;
      }
      running_[id] = {*task, now_unix()};
      record_.runs_started += 1;
      say(fmt::format(
          "started run {} on {} CPU(s){}{}", id, slots, w.resume_now ? ", from its checkpoint" : "",
          choice == PilotChoice::kStartLate
              ? fmt::format(" though it needs about {:.0f} s and the warning comes in {:.0f} s: "
                            "it will checkpoint then",
                            task->expected_seconds, left)
              : ""));
    }
  }

  // Records the runs that ended; whether any did.
  bool book_ends() {
    const std::vector<WorkerEnd> ends = executor_->poll();
    for (const WorkerEnd& e : ends) {
      const auto it = running_.find(e.run_id);
      if (it == running_.end()) continue;
      PoolEnd end;
      end.run_id = e.run_id;
      end.pilot = record_.pilot;
      end.job = record_.job;
      end.host = record_.host;
      end.signaled = e.signaled;
      end.code = e.code;
      end.started_at = it->second.started_at;
      end.ended_at = now_unix();
      const int slots = std::min(it->second.task.worker.slots, executor_->capacity());
      record_.busy_core_seconds += slots * (end.ended_at - end.started_at);
      record_.runs_ended += 1;
      try {
        pool_.record_end(end, it->second.task.file);
      } catch (const std::exception& ex) {
        // The claim stays: the driver finds the run's pilot gone and reads its folder.
        say(fmt::format("cannot record the end of run {}: {}", e.run_id, ex.what()));
      }
      say(fmt::format("run {} ended: {} {}", e.run_id, e.signaled ? "signal" : "exit", e.code));
      running_.erase(it);
    }
    if (!ends.empty()) write_record();
    return !ends.empty();
  }

  // The warning or a cancel: every run checkpoints and exits 75; their ends are recorded.
  void stop_all(int sig) {
    record_.why_ended = sig == SIGUSR1 ? "the allocation's warning signal (USR1)"
                                       : fmt::format("signal {} (scancel or shutdown)", sig);
    // A pilot waiting for work when the signal comes checkpoints nothing: its record says so,
    // so that warnings that cut runs short can be told from those that found it idle.
    if (running_.empty()) record_.why_ended += ", while idle";
    say(fmt::format("{}: asking {} runs to checkpoint", record_.why_ended, running_.size()));
    executor_->stop_all();
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!running_.empty() && std::chrono::steady_clock::now() < until) {
      book_ends();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  PilotOptions o_;
  PackPool pool_;
  std::unique_ptr<Executor> executor_;
  double start_ = 0, warning_at_ = 0;
  PilotRecord record_;
  std::map<std::string, Running> running_;  // by run id
  std::set<std::string> left_;              // runs it said it leaves
};

}  // namespace

int run_pilot(const PilotOptions& options) {
  install_pilot_handlers();
  // A mask inherited from the batch shell must not hide the warning signal.
  sigset_t set;
  sigemptyset(&set);
  for (const int sig : {SIGUSR1, SIGTERM, SIGINT, SIGCHLD}) sigaddset(&set, sig);
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
  Pilot pilot(options);
  return pilot.run();
}

}  // namespace wetsweep
