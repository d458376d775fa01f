// The driver: registers a study's runs in the store, runs them on the local cores, ingests
// their results, and resumes whatever was left unfinished (docs/architecture.md, "The life of
// a run"; the loop itself is session.cpp). It is the only writer of the store; workers write
// only their run folders.
#pragma once

#include <optional>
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

// Exit codes: 0 all runs done (slurm with detach: submitted); 1 some runs failed; 2 bad study
// or input; 75 interrupted (resume with `wetsweep resume`); 4 store, I/O or batch-system error.
int launch(const std::string& study_file, const DriverOptions& opt);
int resume(const std::optional<std::string>& study, const DriverOptions& opt);
// One pass over the studies that run on Slurm (or the one named): book the jobs that ended,
// ingest their results, advance the plans, submit what is ready. 0, or 1 if runs failed.
int sync(const std::optional<std::string>& study, const DriverOptions& opt);

}  // namespace wetsweep
