// The local executor: workers are child processes in a WorkerPool; a worker's end is known by
// its pid, which maps back to its run.
#include <signal.h>

#include <map>

#include "contract/run_folder_files.h"
#include "driver/driver_lock.h"
#include "driver/executor.h"
#include "driver/local/worker_pool.h"

namespace wetsweep {
namespace {

class LocalExecutor final : public Executor {
 public:
  LocalExecutor(int jobs, bool die_with_me) : pool_(jobs, die_with_me) {}

  int capacity() const override { return pool_.capacity(); }
  int free_slots() const override { return pool_.free(); }
  std::string describe() const override {
    return std::to_string(pool_.capacity()) + " local workers";
  }

  Started start(const std::vector<WorkerStart>& batch) override {
    Started started;
    for (const WorkerStart& w : batch) {
      const pid_t pid = pool_.start(w.resume_now ? w.resume_argv : w.fresh_argv,
                                    w.dir + "/" + wetcontract::kWorkerLog, w.slots);
      run_of_[pid] = w.run_id;
      started.places.push_back({w.run_id, host_name(), pid, ""});
    }
    return started;
  }

  std::vector<WorkerEnd> poll() override {
    std::vector<WorkerEnd> ended;
    for (const WorkerExit& e : pool_.reap()) {
      const auto it = run_of_.find(e.pid);
      if (it == run_of_.end()) continue;  // not a worker of this executor
      ended.push_back({it->second, e.signaled, e.code, e.lost, "", "", ""});
      run_of_.erase(it);
    }
    return ended;
  }

  // SIGTERM: wetsim checkpoints and exits 75.
  void stop_all() override { pool_.signal_all(SIGTERM); }

 private:
  WorkerPool pool_;
  std::map<pid_t, std::string> run_of_;
};

}  // namespace

std::unique_ptr<Executor> make_local_executor(int jobs, bool die_with_me) {
  return std::make_unique<LocalExecutor>(jobs, die_with_me);
}

}  // namespace wetsweep
