// Running a child process (no shell) and reading what it printed, within a time limit: a
// cluster's tools (sbatch, squeue, scontrol, sacct), which talk to a controller over the network
// (a dead or hung one must give an error the driver can report, not a driver that waits for
// ever), and wetsim's own verbs (bench, inspect, strip, export) that the reports call.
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
