// Where a run's worker executes. The session (session.cpp) is the one piece of scheduling
// logic: the queue, retries, ingest and the adaptive plans. An executor only starts workers,
// says which ended and how, and asks them all to checkpoint and stop. The local executor runs
// them as child processes on this machine's cores (local_executor.cpp); a cluster executor
// submits them to a batch system behind the same interface.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace wetsweep {

// How a worker ended, by the run it ran.
struct WorkerEnd {
  std::string run_id;
  bool signaled = false;  // killed by a signal (code = the signal), else exited (code = status)
  int code = 0;
  bool lost = false;  // status unknown (reaped elsewhere): the run folder tells
};

// Where a started worker runs, as the store records it (orphans.cpp finds it again there).
struct WorkerPlace {
  std::string host;
  std::int64_t pid = 0;
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual int capacity() const = 0;    // slots in all
  virtual int free_slots() const = 0;  // slots not taken now
  // Starts argv (wetsim and its arguments) for run_id on `slots` slots (at most the capacity),
  // its stdout and stderr appended to log_path.
  virtual WorkerPlace start(const std::string& run_id, const std::vector<std::string>& argv,
                            const std::string& log_path, int slots) = 0;
  virtual std::vector<WorkerEnd> poll() = 0;  // workers that ended since the last call
  virtual void stop_all() = 0;                // every worker: checkpoint and stop (exit 75)
};

// Child processes pinned to the cores of this process's affinity mask (jobs <= 0: all of them).
std::unique_ptr<Executor> make_local_executor(int jobs);

}  // namespace wetsweep
