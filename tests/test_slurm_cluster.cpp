// The one-node Slurm cluster the Slurm tests run on (scripts/slurm_cluster.sh, started and
// stopped by the ctest fixture `slurm`): a job array with a throttle runs, and each task's
// state and exit code are read back from `scontrol show job` and from the job-completion file
// that outlives squeue. This is how the Slurm backend reads its jobs.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <thread>

#include "shell.h"

namespace {

using wetsim::testing::Outcome;
using wetsim::testing::sh;

// key=value pairs of one line of `scontrol show job -o` or of the jobcomp file.
std::map<std::string, std::string> fields(const std::string& line) {
  std::map<std::string, std::string> f;
  static const std::regex kv(R"(([A-Za-z]+)=(\S*))");
  for (auto it = std::sregex_iterator(line.begin(), line.end(), kv); it != std::sregex_iterator();
       ++it) {
    f[(*it)[1]] = (*it)[2];
  }
  return f;
}

TEST(SlurmCluster, ThrottledArrayRunsAndEveryTaskEndIsRead) {
  const char* conf = std::getenv("SLURM_CONF");
  ASSERT_NE(conf, nullptr) << "SLURM_CONF not set: run through ctest (fixture slurm)";
  Outcome o = sh("sinfo -h -o %T");
  ASSERT_EQ(o.rc, 0) << o.output;
  // Up: idle, or running another test's jobs (the Slurm tests may run side by side).
  ASSERT_TRUE(o.output == "idle\n" || o.output == "mixed\n" || o.output == "allocated\n")
      << "the cluster is not up (" << o.output << "); its logs: " << SLURM_DIR << "/log";
  o = sh("sbatch --parsable --output=/dev/null --array=0-3%2 --wrap 'exit $SLURM_ARRAY_TASK_ID'");
  ASSERT_EQ(o.rc, 0) << o.output;
  const std::string job = o.output.substr(0, o.output.find_first_not_of("0123456789"));
  ASSERT_FALSE(job.empty()) << o.output;
  // squeue forgets a job when it ends: an empty answer means every task has ended.
  bool ended = false;
  for (int i = 0; i < 600 && !ended; ++i) {
    o = sh("squeue -h -r -j " + job);
    ended = o.rc == 0 && o.output.empty();
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(ended) << "array " << job << " still queued after 60 s: " << o.output;
  o = sh("scontrol show job -o " + job);
  ASSERT_EQ(o.rc, 0) << o.output;
  std::map<std::string, std::map<std::string, std::string>> task;
  std::size_t at = 0;
  for (std::size_t nl; (nl = o.output.find('\n', at)) != std::string::npos; at = nl + 1) {
    auto f = fields(o.output.substr(at, nl - at));
    if (f.contains("ArrayTaskId")) task[f["ArrayTaskId"]] = f;
  }
  ASSERT_EQ(task.size(), 4u) << o.output;
  for (int t = 0; t < 4; ++t) {
    const auto& f = task[std::to_string(t)];
    EXPECT_EQ(f.at("JobState"), t == 0 ? "COMPLETED" : "FAILED") << t;
    EXPECT_EQ(f.at("ExitCode"), std::to_string(t) + ":0") << t;
  }
  // The jobcomp file: one line per task end, keyed by array job and task.
  std::ifstream in(std::string(SLURM_DIR) + "/log/jobcomp.txt");
  std::map<std::string, std::string> state_of_task;
  for (std::string line; std::getline(in, line);) {
    auto f = fields(line);
    if (f["ArrayJobId"] == job) state_of_task[f["ArrayTaskId"]] = f["JobState"];
  }
  ASSERT_EQ(state_of_task.size(), 4u);
  EXPECT_EQ(state_of_task["0"], "COMPLETED");
  EXPECT_EQ(state_of_task["3"], "FAILED");
}

}  // namespace
