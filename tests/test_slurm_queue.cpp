// What the driver reads from Slurm's tools, on text captured from Slurm 22.05 (squeue -r,
// scontrol show job -o, the jobcomp/filetxt file, sacct -P, scontrol show config), and the
// scripts it writes: the job array (chunked to MaxArraySize, throttled with %K) and a run's
// own batch script. No cluster needed.
#include <gtest/gtest.h>

#include <regex>

#include "driver/slurm/slurm_batch.h"
#include "driver/slurm/slurm_executor.h"
#include "driver/slurm/slurm_queue.h"

namespace wetsweep {
namespace {

TEST(SlurmQueue, SqueueListsEachArrayTaskByItsId) {
  const auto q = parse_squeue(
      "8_3|PENDING|wetsweep-367dd8f9-20261216-084420-4047-1\n"
      "8_0|RUNNING|wetsweep-367dd8f9-20261216-084420-4047-1\n"
      "12|RUNNING|wrap\n\n");
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q.at("8_3").state, "PENDING");
  EXPECT_EQ(q.at("8_0").name, "wetsweep-367dd8f9-20261216-084420-4047-1");
  EXPECT_EQ(q.at("12").name, "wrap");
}

TEST(SlurmQueue, JobRecordsGiveStateAndExitCodeByArrayTaskAndTheLastLineWins) {
  const std::string scontrol =
      "JobId=9 ArrayJobId=5 ArrayTaskId=0 JobName=wetsweep-x JobState=FAILED "
      "Reason=NonZeroExitCode "
      "Dependency=(null) ExitCode=75:0 RunTime=00:00:31\n"
      "JobId=10 ArrayJobId=5 ArrayTaskId=1 JobName=wetsweep-x JobState=CANCELLED ExitCode=0:15\n"
      "JobId=11 ArrayJobId=5 ArrayTaskId=2 JobName=wetsweep-x JobState=RUNNING ExitCode=0:0\n"
      "JobId=12 JobName=wrap JobState=COMPLETED ExitCode=0:0\n";
  const auto e = parse_job_records(scontrol, "scontrol");
  ASSERT_EQ(e.size(), 3u) << "a running task has not ended";
  EXPECT_EQ(e.at("5_0").state, "FAILED");
  EXPECT_EQ(e.at("5_0").exit_code, 75);
  EXPECT_EQ(e.at("5_0").signal, 0);
  EXPECT_EQ(e.at("5_1").state, "CANCELLED");
  EXPECT_EQ(e.at("5_1").signal, 15);
  EXPECT_EQ(e.at("12").state, "COMPLETED");
  EXPECT_EQ(e.at("12").source, "scontrol");
  // jobcomp: a requeue writes a line too (JobState=PENDING); the last line of a job counts.
  const std::string jobcomp =
      "JobId=2 UserId=root(0) Name=wetsweep-x JobState=TIMEOUT Partition=debug "
      "ArrayJobId=1 ArrayTaskId=0 DerivedExitCode=0:0 ExitCode=0:0\n"
      "JobId=3 UserId=root(0) Name=wetsweep-x JobState=NODE_FAIL ArrayJobId=1 ArrayTaskId=1 "
      "ExitCode=0:0\n"
      "JobId=3 UserId=root(0) Name=wetsweep-x JobState=COMPLETED ArrayJobId=1 ArrayTaskId=1 "
      "ExitCode=0:0\n";
  const auto c = parse_job_records(jobcomp, "jobcomp");
  EXPECT_EQ(c.at("1_0").state, "TIMEOUT");
  EXPECT_EQ(c.at("1_1").state, "COMPLETED");
}

TEST(SlurmQueue, SacctLinesAndConfigValuesAreRead) {
  const auto s = parse_sacct("15_0|FAILED|3:0\n15_1|CANCELLED by 0|0:15\n15_2|RUNNING|0:0\n");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s.at("15_0").exit_code, 3);
  EXPECT_EQ(s.at("15_1").state, "CANCELLED");
  EXPECT_EQ(s.at("15_1").signal, 15);
  const std::string config =
      "JobCompLoc              = /tmp/wetgranular-slurm/log/jobcomp.txt\n"
      "JobCompType             = jobcomp/filetxt\n"
      "MaxArraySize            = 1001\n";
  EXPECT_EQ(config_value(config, "MaxArraySize"), "1001");
  EXPECT_EQ(config_value(config, "JobCompLoc"), "/tmp/wetgranular-slurm/log/jobcomp.txt");
  EXPECT_EQ(config_value(config, "MaxJobCount"), std::nullopt);
}

// What sbatch prints when it refuses, as Slurm 22.05 words it (the reason on the line before
// the policy line; the full-controller and dead-controller lines as this machine's one-node
// cluster printed them with MaxJobCount reached and slurmctld stopped).
TEST(SlurmQueue, RefusalsThatPassAreToldFromThoseThatWouldComeAgain) {
  const std::string policy =
      "sbatch: error: Batch job submission failed: Job violates accounting/QOS policy (job "
      "submit limit, user's size and/or time limits)\n";
  struct Case {
    std::string text;
    bool queued, passes;
  };
  const std::vector<Case> cases = {
      {"sbatch: error: QOSMaxSubmitJobPerUserLimit\n" + policy, true, true},
      {"sbatch: error: AssocMaxSubmitJobLimit\n" + policy, true, true},
      {"sbatch: error: qosmaxsubmitjobperuserlimit\n" + policy, false, true},
      {policy, true, true},    // no reason line: the user's own jobs are what fills it
      {policy, false, false},  // nothing of the user queued: the job itself breaks it
      {"sbatch: error: QOSMaxWallDurationPerJobLimit\n" + policy, true, false},
      {"sbatch: error: Slurm temporarily unable to accept job, sleeping and retrying\n", false,
       true},
      {"sbatch: error: Batch job submission failed: Unable to contact slurm controller (connect "
       "failure)\n",
       false, true},
      {"sbatch: error: Batch job submission failed: Socket timed out on send/recv operation\n",
       false, true},
      {"sbatch: error: Batch job submission failed: Invalid partition name specified\n", true,
       false},
      {"sbatch: error: Batch job submission failed: Invalid job array specification\n", true,
       false},
  };
  for (const Case& c : cases) {
    const SbatchRefusal r = classify_sbatch_refusal(c.text, c.queued);
    EXPECT_EQ(r.passes, c.passes) << c.text << " (user has jobs queued: " << c.queued << ")";
    EXPECT_FALSE(r.why.empty());
  }
  EXPECT_EQ(classify_sbatch_refusal("sbatch: error: AssocMaxSubmitJobLimit\n" + policy, true).why,
            "the per-user job limit (MaxSubmitJobs)");
}

// sacctmgr -n -P prints one limit per association or QOS line, empty where none is set.
TEST(SlurmQueue, TheTightestJobLimitIsReadFromSacctmgr) {
  EXPECT_EQ(parse_job_limit("\n\n"), std::nullopt);
  EXPECT_EQ(parse_job_limit("500\n\n200\n"), 200);
  EXPECT_EQ(parse_job_limit("junk\n-3\n0\n12|\n"), 12);  // 0 and junk set nothing
  EXPECT_EQ(parse_job_limit("99999999999999\n"), std::nullopt);  // not a number Slurm keeps
}

TEST(SlurmQueue, TheClusterEndsACancelledTimedOutFailedOrPreemptedJobNotTheRun) {
  for (const char* s :
       {"CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "BOOT_FAIL", "DEADLINE"}) {
    EXPECT_TRUE(ended_by_cluster(s)) << s;
  }
  for (const char* s : {"COMPLETED", "FAILED", "OUT_OF_MEMORY"})
    EXPECT_FALSE(ended_by_cluster(s)) << s;
}

TEST(SlurmArrays, ChunksRespectMaxArraySize) {
  EXPECT_EQ(array_chunks(0, 1001), std::vector<int>{});
  EXPECT_EQ(array_chunks(4, 1001), std::vector<int>{4});
  EXPECT_EQ(array_chunks(1001, 1001), std::vector<int>{1001});
  EXPECT_EQ(array_chunks(2500, 1001), (std::vector<int>{1001, 1001, 498}));
  EXPECT_EQ(array_chunks(3, 1), (std::vector<int>{1, 1, 1}));
}

TEST(SlurmArrays, ArrayScriptThrottlesAndSendsEachTaskToItsRunsScript) {
  SlurmOptions o;
  o.time_limit = "2-00:00:00";
  o.partition = "long";
  o.throttle = 8;
  o.extra = {"--exclusive"};
  const std::string s =
      slurm_array_script(o, {"wetsweep-abcd1234-x", "/scratch/st/slurm/x", 12, 4});
  EXPECT_NE(s.find("#SBATCH --array=0-11%8\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --output=/scratch/st/slurm/x/tasks/%a/worker.log\n"),
            std::string::npos);
  EXPECT_NE(s.find("#SBATCH --cpus-per-task=4\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --partition=long\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --exclusive\n"), std::string::npos);
  EXPECT_NE(s.find("#SBATCH --signal=B:USR1@300\n"), std::string::npos);
  EXPECT_NE(
      s.find("exec /bin/bash '/scratch/st/slurm/x'/tasks/\"$SLURM_ARRAY_TASK_ID\"/wetsim.sbatch"),
      std::string::npos)
      << s;
}

TEST(SlurmArrays, RunScriptResumesWhenACheckpointIsThereAndForwardsTheSignals) {
  SlurmOptions o;
  const std::string s =
      slurm_batch_script(o, {"wetsim-0123",
                             "/scratch/st/0123",
                             2,
                             {"/opt/wetsim", "run", "/scratch/st/0123/request.json"},
                             {"/opt/wetsim", "run", "--resume", "/scratch/st/0123"}});
  EXPECT_NE(s.find("#SBATCH --output=/scratch/st/0123/worker.log\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --open-mode=append\n"), std::string::npos);
  EXPECT_NE(s.find("trap 'forward USR1' USR1"), std::string::npos);
  EXPECT_NE(s.find("trap 'forward TERM' TERM"), std::string::npos);
  const auto resume = s.find("'/opt/wetsim' 'run' '--resume' '/scratch/st/0123' &");
  const auto fresh = s.find("'/opt/wetsim' 'run' '/scratch/st/0123/request.json' &");
  ASSERT_NE(resume, std::string::npos) << s;
  ASSERT_NE(fresh, std::string::npos) << s;
  EXPECT_LT(s.find("if [ -e checkpoint.bin ]"), resume);
  EXPECT_LT(resume, s.find("else"));
  EXPECT_LT(s.find("rm -f spec.json run.h5"), fresh);  // a fresh start clears old leftovers
  EXPECT_NE(s.find("exit $rc"), std::string::npos);
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
}

// A packed allocation: nodes x cpus, one pilot per node by srun, the warning passed on to it.
TEST(SlurmArrays, PilotAllocationScriptStartsOnePilotPerNodeAndForwardsTheWarning) {
  SlurmOptions o;
  o.time_limit = "4:00:00";
  o.signal_seconds = 300;
  o.pack.cpus = 64;
  o.pack.nodes = 2;
  o.pack.idle_seconds = 30;
  o.pack.start_late = true;
  const std::string s = slurm_pilot_script(
      o, {"wetpilot-1234abcd-x", "/opt/wetsweep", "/scratch/st/slurm/pool",
          "/scratch/st/slurm/pool/logs", 14400});
  for (const char* line :
       {"#SBATCH --job-name=wetpilot-1234abcd-x\n", "#SBATCH --output=/scratch/st/slurm/pool/logs/%j.log\n",
        "#SBATCH --time=4:00:00\n", "#SBATCH --signal=B:USR1@300\n",
        "#SBATCH --cpus-per-task=64\n", "#SBATCH --ntasks=2\n", "#SBATCH --nodes=2\n",
        "#SBATCH --ntasks-per-node=1\n", "trap 'forward USR1' USR1\n", "trap 'forward TERM' TERM\n",
        "srun --ntasks-per-node=1 --cpus-per-task=64 '/opt/wetsweep' 'pilot' '--pool' "
        "'/scratch/st/slurm/pool' '--cpus' '64' '--walltime' '14400' '--signal-seconds' '300' "
        "'--idle-seconds' '30' '--start-late' &\n",
        "exit $rc\n"}) {
    EXPECT_NE(s.find(line), std::string::npos) << line << "\n" << s;
  }
  o.pack.nodes = 1;
  EXPECT_EQ(slurm_pilot_script(o, {"n", "/w", "/p", "/p/logs", 60}).find("--nodes"),
            std::string::npos);
}

TEST(SlurmArrays, SubmissionTagIsTheSameForTheSameFolderAndDiffersOtherwise) {
  EXPECT_EQ(submission_tag("/scratch/a/store"), submission_tag("/scratch/a/store/"));
  EXPECT_NE(submission_tag("/scratch/a/store"), submission_tag("/scratch/b/store"));
  EXPECT_TRUE(std::regex_match(submission_tag("/x"), std::regex("[0-9a-f]{8}")));
}

}  // namespace
}  // namespace wetsweep
