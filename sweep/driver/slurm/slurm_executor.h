// The Slurm executor: the session's workers as tasks of job arrays (sbatch --parsable, one
// array per core count, chunked to the cluster's MaxArraySize), each task running its run's
// batch script (slurm_batch.h) in the run folder on the shared file system. Its jobs outlive
// the driver: the store keeps each run's job, and a submission's job name and folder
// (STORE_FOLDER/slurm/NAME/) map its tasks back to runs, so that a driver started later, in
// another shell or from cron, finds every task again from squeue alone, even one submitted
// by a driver killed before it could record the job.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "driver/executor.h"
#include "study/slurm_options.h"

namespace wetsweep {

// With options.pack set, the packed executor (pack_executor.cpp): pilots in allocations.
std::unique_ptr<Executor> make_slurm_executor(const std::filesystem::path& root,
                                              const SlurmOptions& options);
std::unique_ptr<Executor> make_pack_executor(const std::filesystem::path& root,
                                             const SlurmOptions& options);

// The runs among `runs` (running on Slurm by the store, their folders in `root`) whose job is
// still in the queue, or whose pilot still runs them: another backend must not take them
// over. Runs still waiting in the pool are taken back out of it.
std::vector<std::string> runs_still_queued(const std::filesystem::path& root,
                                           const std::vector<wetstore::RunRecord>& runs);
// The store has no open run: the pilots of its packed allocations end once idle, instead of
// waiting idle_seconds for more work (a no-op without a pool).
void close_pool(const std::filesystem::path& root);
std::vector<std::string> runs_in_pool(const std::filesystem::path& root,
                                      const std::vector<wetstore::RunRecord>& runs);

// Sizes of the arrays that submit n tasks when an array holds at most max_array_size.
std::vector<int> array_chunks(int n, int max_array_size);

// The submissions of the store in folder `root` carry this in their job names (8 hex digits
// of the folder's path), so that two stores never take each other's jobs.
std::string submission_tag(const std::filesystem::path& root);

}  // namespace wetsweep
