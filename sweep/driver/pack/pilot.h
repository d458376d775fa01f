// `wetsweep pilot`: what runs on each node of a packed Slurm allocation. It takes ready runs out
// of the pool (pack_pool.h) and runs them back to back on its CPUs with the local executor's
// pinning, until nothing is left that it can start for idle_seconds or its allocation's
// warning signal comes. It starts a run only if the run's expected time (from the store's
// measured speed) ends before the warning, or, with start_late, starts it anyway; it says which
// in its log. At the warning (USR1) or scancel's TERM every run checkpoints (wetsim exits 75),
// each end is recorded, and the pilot exits: the runs go on in the next allocation, bit for
// bit. Its workers die with it (SIGTERM, hence a checkpoint) if the pilot itself is killed.
// It never opens the store.
#pragma once

#include <filesystem>
#include <string>

namespace wetsweep {

struct PilotOptions {
  std::filesystem::path pool;  // RUNS/slurm/pool
  int cpus = 1;
  double walltime_seconds = 0;  // the allocation's time limit (0: none known)
  double signal_seconds = 0;    // its warning comes this long before the limit
  double idle_seconds = 60;
  bool start_late = false;
};

int run_pilot(const PilotOptions& options);

}  // namespace wetsweep
