// What a Slurm cluster says about jobs, read with its own tools: squeue for the jobs still
// queued or running, then for a job that has left the queue, whatever the cluster keeps of
// its end: `scontrol show job` (for MinJobAge seconds), sacct (where accounting runs), or
// the jobcomp/filetxt file (one key=value line per job end, the last one counts). The
// parsers are separate from the calls so that they can be tested on captured text.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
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

// Why sbatch turned a submission away, read from what it printed: whether the refusal passes
// (a per-user or QOS limit on jobs queued, a controller that is full, busy or unreachable:
// back off and try again) or would come again (an unknown partition, an invalid array, a job
// that breaks a policy while the user has nothing queued: an error for the user to fix).
struct SbatchRefusal {
  bool passes = false;
  std::string why;  // in a few words, for status: "the per-user job limit (MaxSubmitJobs)"
};
SbatchRefusal classify_sbatch_refusal(const std::string& text, bool user_has_queued_jobs);

// Limits on jobs in the queue, as `sacctmgr -n -P` prints one column of them (MaxSubmit of
// the user's associations, MaxSubmitPU of a QOS): the smallest positive one, nullopt if none.
std::optional<int> parse_job_limit(const std::string& text);

// sbatch refused a submission (SlurmCluster::submit).
class SubmitRefused : public std::runtime_error {
 public:
  SubmitRefused(const std::string& what, SbatchRefusal refusal, bool uncertain)
      : std::runtime_error(what), refusal(std::move(refusal)), uncertain(uncertain) {}
  SbatchRefusal refusal;
  bool uncertain;  // sbatch did not answer in time: the job may be in the queue all the same
};

// The cluster, through its tools. Each call throws ExecutorError (executor.h) naming the tool
// and what it said when the tool fails or does not answer.
class SlurmCluster {
 public:
  std::map<std::string, QueuedTask> queued() const;  // this user's tasks still in the queue
  // How each of `jobs` ended, for those some record knows.
  std::map<std::string, JobEnd> ends(const std::vector<std::string>& jobs) const;
  // sbatch --parsable ARGS SCRIPT: the job id. Throws SubmitRefused when sbatch refuses or
  // does not answer within 30 s (it retries by itself while the controller is full, for
  // minutes), ExecutorError when it cannot run at all.
  std::string submit(const std::vector<std::string>& args, const std::string& script) const;
  int max_array_size() const;  // MaxArraySize: array indices run from 0 to this - 1
  // How many more jobs this user may put in the queue now, under the controller's MaxJobCount
  // (every user's job records, finished ones kept MinJobAge seconds included) and, where
  // accounting runs, the user's MaxSubmitJobs and the QOS's MaxSubmitJobsPerUser; each array
  // task counts as a job. `why` says which limit is the tightest.
  int room_in_queue(const std::string& qos, std::string& why) const;

 private:
  std::string config() const;
  mutable std::string config_;
};

}  // namespace wetsweep
