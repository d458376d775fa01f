// Running a cluster's command-line tool (sbatch, squeue, scontrol, sacct) and reading what it
// printed. The tools talk to a controller over the network: a dead or hung one must give an
// error the driver can report, not a driver that waits for ever, so every call has a time limit.
#pragma once

#include <string>
#include <vector>

namespace wetsweep {

struct CommandOutput {
  int status = -1;  // exit status; -1 if it could not start, was killed or timed out
  bool timed_out = false;
  std::string out, err;  // stdout and stderr
  bool ok() const { return status == 0; }
  // "sbatch exited 1: <stderr>" / "could not run sbatch: No such file" / "... timed out".
  std::string failure(const std::string& what) const;
};

// argv[0] is looked up in PATH; no shell is involved.
CommandOutput run_command(const std::vector<std::string>& argv, double timeout_seconds = 60);

}  // namespace wetsweep
