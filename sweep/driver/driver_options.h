// What a driver is asked to do from the command line: the store, the workers, the backend. Its
// own header so that the session (the loop, below launch and resume) need not include driver.h.
#pragma once

#include <string>

namespace wetsweep {

struct DriverOptions {
  std::string db;             // the SQLite file; run folders live beside it, or in runs_folder
  std::string runs_folder;    // "": where the store has them (beside it for a new store)
  int jobs = 0;               // 0: the cores this process may use
  std::string wetsim;         // the engine executable ("" = beside wetsweep)
  bool live = false;          // a terminal: redraw a progress line instead of logging lines
  bool retry_failed = false;  // start failed runs again from scratch (after fixing the cause)
  double dry_run_speed = 0;   // > 0: launch only lists the runs and their cost, estimating the
                              // time at this many particle-steps per second per worker
  std::string backend;        // "local" or "slurm"; "": the one the study last ran on (local)
  std::string slurm_overrides =
      "{}";                 // JSON object: keys of the "slurm" block from the command line
  bool detach = false;      // slurm: submit what is ready and return (sync takes it from there)
  double poll_seconds = 5;  // slurm: between looks at the queue while waiting
};

}  // namespace wetsweep
