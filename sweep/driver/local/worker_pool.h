// Local worker processes: one slot per core this process may use (its affinity mask); a
// worker takes as many slots as its run has threads (numerics.threads) and is pinned to their
// cores; its output is appended to a log in its run folder. A run with more threads than the
// pool has slots (--jobs 1 and numerics.threads 2) takes every slot and is not pinned: pinned to
// fewer cores than threads, its threads would share one core, and OpenMP, seeing fewer cores
// than threads at its start, throttles its spin-waits for the run's whole life (GOMP_SPINCOUNT
// in libgomp's manual): a two-thread L = 120 run went at 2.2e7 particle-steps/s so, against
// 4.0e7 on two cores, and widening its mask later did not bring the speed back.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace wetsweep {

struct WorkerExit {
  pid_t pid = 0;
  bool signaled = false;  // killed by a signal (code = the signal), else exited (code = status)
  int code = 0;
  bool lost = false;  // reaped by someone else: status unknown (the run folder tells)
};

class WorkerPool {
 public:
  // jobs <= 0: the cores in this process's affinity mask. Restores SIGCHLD's default
  // disposition: inherited as ignored, children would be reaped by the kernel and their exit
  // statuses lost.
  // die_with_me: each worker gets SIGTERM (wetsim checkpoints and exits 75) when this process
  // dies, even by kill -9: a pilot's workers must not outlive their allocation's pilot.
  explicit WorkerPool(int jobs, bool die_with_me = false);
  int capacity() const { return static_cast<int>(cores_.size()); }
  int active() const;  // busy slots
  int free() const { return capacity() - active(); }
  // Starts argv[0] with argv on `slots` free slots, stdout and stderr appended to log_path;
  // returns its pid. More slots than the capacity: all of them, the worker not pinned.
  pid_t start(const std::vector<std::string>& argv, const std::string& log_path, int slots = 1);
  std::vector<WorkerExit> reap();  // children that ended since the last call (no waiting)
  void signal_all(int sig) const;

  static int usable_cores();

 private:
  std::vector<int> cores_;   // cpu ids to pin to, one slot each
  bool die_with_me_ = false;
  std::vector<pid_t> slot_;  // pid in each slot, 0 = free (a threaded worker holds several)
};

}  // namespace wetsweep
