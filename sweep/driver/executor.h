// Where a run's worker executes. The session (session.cpp) is the one piece of scheduling
// logic: the queue, retries, ingest and the adaptive plans. An executor only starts workers,
// says which ended and how, and asks them all to checkpoint and stop. The local executor runs
// them as child processes on this machine's cores (local_executor.cpp); the Slurm executor
// submits them as job arrays (slurm_executor.cpp), whose jobs outlive the driver.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/whole_file.h"
#include "run_store.h"

namespace wetsweep {

// A batch system's tool failed or did not answer (the message names it and what it said).
class ExecutorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file a backend writes (a batch script, a pilot's task or its end): whole or not at all
// (common/whole_file.h), and a failure an ExecutorError like the backend's others.
inline void write_backend_file(const std::filesystem::path& path, const std::string& text) {
  try {
    write_whole_file(path, text);
  } catch (const WholeFileError& e) {
    throw ExecutorError(e.what());
  }
}

// A worker to start: a fresh start, or a resume from the folder's checkpoint. The folder is
// ready for either (session.cpp); resume_now says which applies at this moment (a batch
// script decides again when its allocation starts).
struct WorkerStart {
  std::string run_id;
  std::string dir;  // absolute
  std::vector<std::string> fresh_argv, resume_argv;
  bool resume_now = false;
  int slots = 1;  // cores: the run's numerics.threads (a smaller local pool gives it all, unpinned)
  double expected_seconds = -1;  // at the store's measured speed (-1: not known); pilots use it
};

// How a worker ended, by the run it ran.
struct WorkerEnd {
  std::string run_id;
  bool signaled = false;  // killed by a signal (code = the signal), else exited (code = status)
  int code = 0;
  bool lost = false;        // status unknown: the run folder tells
  std::string cluster_end;  // the batch system ended it (CANCELLED, TIMEOUT, NODE_FAIL, ...)
  std::string job;          // its batch job, if any
  std::string host;         // where it ran, when only its end says (a pilot's node)
};

// Where a started worker runs, as the store records it: a host and pid for a local worker
// (orphans.cpp finds it again there), a batch job for a cluster's.
struct WorkerPlace {
  std::string run_id;
  std::string host;
  std::int64_t pid = 0;
  std::string job;
};

// What start() did with a batch: the workers it started, and why it left the others for later
// (they go back to the session's queue). `refused`: the batch system turned the submission
// away for a reason that passes (a limit, a busy or unreachable controller); the session backs
// off (backoff.h). `error`: a refusal that would only come again (a partition that does not
// exist); the session books the workers started before it, then stops with the error.
struct Started {
  std::vector<WorkerPlace> places;
  std::string refused;
  std::string error;
};

class Executor {
 public:
  virtual ~Executor() = default;
  virtual int capacity() const = 0;          // slots in all
  virtual int free_slots() const = 0;        // slots not taken now
  virtual std::string describe() const = 0;  // "2 local workers", "Slurm job arrays"
  // How many more workers the batch system takes now (its queue limits), and which limit that
  // is; throws ExecutorError when the batch system cannot say (its controller is down).
  virtual int room() { return 1 << 30; }
  virtual std::string room_limit() const { return ""; }
  // Starts the workers it can (each on at most the capacity), their stdout and stderr appended
  // to their folder's worker.log. Throws ExecutorError if it could start none for a reason
  // that would come again.
  virtual Started start(const std::vector<WorkerStart>& batch) = 0;
  virtual std::vector<WorkerEnd> poll() = 0;  // workers that ended since the last call
  virtual void stop_all() = 0;                // every worker: checkpoint and stop (exit 75)
  // Whether workers go on without the driver (batch jobs): a stopping driver then leaves them
  // running, and the next one takes them up again with reattach().
  virtual bool outlives_driver() const { return false; }
  // The store's running runs that this executor may still be running; returns the workers it
  // watches from now on: those, and any the store does not know yet (a driver killed between
  // submitting and recording).
  virtual std::vector<WorkerPlace> reattach(const std::vector<wetstore::RunRecord>& running) {
    (void)running;
    return {};
  }
};

// Child processes pinned to the cores of this process's affinity mask (jobs <= 0: all of them).
// die_with_me: they get SIGTERM when this process dies (a pilot's; worker_pool.h).
std::unique_ptr<Executor> make_local_executor(int jobs, bool die_with_me = false);

}  // namespace wetsweep
