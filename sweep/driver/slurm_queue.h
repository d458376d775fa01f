// What a Slurm cluster says about jobs, read with its own tools: squeue for the jobs still
// queued or running, then for a job that has left the queue, whatever the cluster keeps of
// its end: `scontrol show job` (for MinJobAge seconds), sacct (where accounting runs), or
// the jobcomp/filetxt file (one key=value line per job end, the last one counts). The
// parsers are separate from the calls so that they can be tested on captured text.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace wetsweep {

// A job array task as squeue lists it with -r: "1234_5", its state and the array's name.
struct QueuedTask {
  std::string state;  // PENDING, RUNNING, COMPLETING, ...
  std::string name;
};

// How a job ended: JobState and ExitCode "code:signal".
struct JobEnd {
  std::string state;  // COMPLETED, FAILED, CANCELLED, TIMEOUT, NODE_FAIL, PREEMPTED, ...
  int exit_code = 0;
  int signal = 0;
  std::string source;  // which record told: scontrol, sacct, jobcomp
};

// Lines "ID|STATE|NAME" (squeue -h -r -o '%i|%T|%j').
std::map<std::string, QueuedTask> parse_squeue(const std::string& text);
// Lines of key=value words (scontrol show job -o; jobcomp/filetxt), by array task "A_T"
// (or JobId for a job outside an array); the last line of a job wins, since a requeue
// writes one too. Lines of jobs still pending or running are skipped.
std::map<std::string, JobEnd> parse_job_records(const std::string& text, const std::string& source);
// Lines "JobID|State|ExitCode" (sacct -X -n -P -o JobID,State,ExitCode).
std::map<std::string, JobEnd> parse_sacct(const std::string& text);
// A value of `scontrol show config` ("MaxArraySize = 1001"); nullopt if absent.
std::optional<std::string> config_value(const std::string& config_text, const std::string& key);
// Whether a job state is one the cluster imposed (cancel, time limit, node failure,
// preemption): the run was not at fault and goes on from its checkpoint.
bool ended_by_cluster(const std::string& state);

// The cluster, through its tools. Each call throws ExecutorError (executor.h) naming the tool
// and what it said when the tool fails or does not answer.
class SlurmCluster {
 public:
  std::map<std::string, QueuedTask> queued() const;  // this user's tasks still in the queue
  // How each of `jobs` ended, for those some record knows.
  std::map<std::string, JobEnd> ends(const std::vector<std::string>& jobs) const;
  // sbatch --parsable ARGS SCRIPT: the job id.
  std::string submit(const std::vector<std::string>& args, const std::string& script) const;
  int max_array_size() const;  // MaxArraySize: array indices run from 0 to this - 1

 private:
  std::string config() const;
  mutable std::string config_;
};

}  // namespace wetsweep
