// Local worker processes: one wetsim per core this process may use (its affinity mask),
// each pinned to one of those cores, its output appended to a log in its run folder.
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
  explicit WorkerPool(int jobs);
  int capacity() const { return static_cast<int>(cores_.size()); }
  int active() const;
  // Starts argv[0] with argv, stdout and stderr appended to log_path; returns its pid.
  pid_t start(const std::vector<std::string>& argv, const std::string& log_path);
  std::vector<WorkerExit> reap();  // children that ended since the last call (no waiting)
  void signal_all(int sig) const;

  static int usable_cores();

 private:
  std::vector<int> cores_;   // cpu ids to pin to, one slot each
  std::vector<pid_t> slot_;  // pid in each slot, 0 = free
};

}  // namespace wetsweep
