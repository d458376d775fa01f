// The local executor: workers are child processes in a WorkerPool; a worker's end is known by
// its pid, which maps back to its run.
#include <signal.h>

#include <map>

#include "driver/driver_lock.h"
#include "driver/executor.h"
#include "driver/worker_pool.h"

namespace wetsweep {
namespace {

class LocalExecutor final : public Executor {
 public:
  explicit LocalExecutor(int jobs) : pool_(jobs) {}

  int capacity() const override { return pool_.capacity(); }
  int free_slots() const override { return pool_.free(); }

  WorkerPlace start(const std::string& run_id, const std::vector<std::string>& argv,
                    const std::string& log_path, int slots) override {
    const pid_t pid = pool_.start(argv, log_path, slots);
    run_of_[pid] = run_id;
    return {host_name(), pid};
  }

  std::vector<WorkerEnd> poll() override {
    std::vector<WorkerEnd> ended;
    for (const WorkerExit& e : pool_.reap()) {
      const auto it = run_of_.find(e.pid);
      if (it == run_of_.end()) continue;  // not a worker of this executor
      ended.push_back({it->second, e.signaled, e.code, e.lost});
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

std::unique_ptr<Executor> make_local_executor(int jobs) {
  return std::make_unique<LocalExecutor>(jobs);
}

}  // namespace wetsweep
