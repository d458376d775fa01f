// The batch script of one run on Slurm, written into its run folder (wetsim.sbatch) so that a
// user can read it and resubmit it by hand. Each allocation runs wetsim in the folder, resuming
// from the folder's own checkpoint when there is one; Slurm's warning signal before the time
// limit (--signal=B:USR1@N to the batch shell, forwarded to wetsim, which runs in the
// background so that the shell's trap can run at once) makes wetsim checkpoint and exit 75,
// and the next allocation goes on from there, bit for bit.
#pragma once

#include <string>
#include <vector>

#include "study/slurm_options.h"

namespace wetsweep {

struct SlurmTask {
  std::string job_name;
  std::string run_dir;                   // absolute
  int cpus = 1;                          // numerics.threads
  std::vector<std::string> fresh_argv;   // wetsim run request.json --out DIR ...
  std::vector<std::string> resume_argv;  // wetsim run --resume DIR ...
};

std::string slurm_batch_script(const SlurmOptions& options, const SlurmTask& task);

// One submission of several runs: a job array whose task i runs the batch script of the i-th
// run, in its folder. The submission folder holds tasks/I, a link to task I's run folder, so
// that each task's output lands in its own run's worker.log; the array line (with Slurm's
// %K throttle) is in the script, so that `sbatch array.sbatch` resubmits it by hand.
struct SlurmArray {
  std::string job_name;  // the driver finds its tasks in squeue by it
  std::string folder;    // absolute: the submission folder
  int tasks = 1;
  int cpus = 1;
};
std::string slurm_array_script(const SlurmOptions& options, const SlurmArray& array);

// One packed allocation (study key slurm.pack): pack.nodes nodes with pack.cpus CPUs each, a
// pilot on each node started by srun (`wetsweep pilot`, driver/pilot.h), taking its runs from
// the pool. Its log goes to LOG_FOLDER/JOBID.log; every run's output still goes to its own
// worker.log.
struct SlurmPilotAllocation {
  std::string job_name;
  std::string wetsweep;    // absolute
  std::string pool;        // absolute: RUNS/slurm/pool
  std::string log_folder;  // absolute
  long long walltime_seconds = 0;
};
std::string slurm_pilot_script(const SlurmOptions& options, const SlurmPilotAllocation& a);

// A word for the shell: single-quoted, with embedded single quotes escaped.
std::string shell_quote(const std::string& word);

}  // namespace wetsweep
