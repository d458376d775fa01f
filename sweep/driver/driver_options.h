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
  bool dry_run = false;       // launch only lists the runs, what is done and what the rest costs,
  double dry_run_speed = 0;   // timed at this many particle-steps/s per worker (0: measured)
  bool register_only = false;  // launch registers the study's runs and returns (resume runs them)
  std::string backend;        // "local" or "slurm"; "": the one the study last ran on (local)
  std::string slurm_overrides =
      "{}";                 // JSON object: keys of the "slurm" block from the command line
  bool detach = false;      // slurm: submit what is ready and return (sync takes it from there)
  std::string notify;       // a command for study events ("": the study's "notify" key, if any)
  double notify_stall_minutes = 60;  // nothing ended this long while runs run: "stalled"
  double poll_seconds = 5;  // slurm: between looks at the queue while waiting
  // slurm: after a refusal (sbatch turned away, squeue unanswered), wait this long before
  // asking again, doubling after each refusal in a row up to the most (backoff.h).
  double backoff_first_seconds = 30;
  double backoff_max_seconds = 900;
};

}  // namespace wetsweep
