// The Slurm backend end to end, on the one-node cluster the fixture `slurm` starts: studies
// launched with --backend slurm give the local backend's results bit for bit; a run longer
// than its allocation chains across allocations; scancel, a driver killed with -9 and a
// study moved between backends lose nothing; `sync` alone drives a bisection. Every wait is
// on a state (the queue, the store, a file), bounded so that a hang fails instead of blocking.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "driver/slurm/slurm_executor.h"
#include "driver/slurm/slurm_queue.h"
#include "shell.h"
#include "slurm_helpers.h"
#include "temp_dir.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

using namespace slurm_testing;

TEST(SlurmDriver, SmallStudyGivesTheLocalBackendsResults) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_driver", "small");
  const std::string study = write_study(dir, 30, 2, {{"time", "10"}, {"throttle", 3}});
  std::jthread ref = local_reference(dir + "/local", study);
  const Outcome o = sweep(dir, "--backend slurm --poll-seconds 0.5 launch " + study);
  ref.join();
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("4 runs, 4 new"), std::string::npos) << o.output;
  EXPECT_EQ(count_of(o.output, "wetsweep: finished"), 4) << o.output;
  expect_equal_to_local(dir, "tiny");
  // One array of four, throttled to three at once, and each run's own script for a
  // resubmission by hand.
  int arrays = 0;
  for (const auto& e : fs::directory_iterator(dir + "/store/wetsweep.sqlite.runs/slurm")) {
    ++arrays;
    std::ifstream f(e.path() / "array.sbatch");
    const std::string script((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_NE(script.find("#SBATCH --array=0-3%3\n"), std::string::npos) << script;
    EXPECT_NE(script.find("#SBATCH --time=10\n"), std::string::npos) << script;
  }
  EXPECT_EQ(arrays, 1);
  // The chunk size comes from the cluster (scripts/slurm_cluster.sh sets MaxArraySize=1001).
  EXPECT_EQ(SlurmCluster().max_array_size(), 1001);
  const Outcome status = sweep(dir, "status");
  EXPECT_NE(status.output.find("done 4, failed 0 (on slurm)"), std::string::npos) << status.output;
  for (const auto& e : fs::directory_iterator(dir + "/store/wetsweep.sqlite.runs")) {
    if (fs::exists(e.path() / "result.json")) {
      EXPECT_TRUE(fs::exists(e.path() / "wetsim.sbatch")) << e.path();
    }
  }
}

TEST(SlurmDriver, RunLongerThanItsAllocationChainsAcrossThreeAndEqualsALocalRun) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_driver", "three");
  // About two minutes of work on one core: more than two allocations, each cut short by the
  // warning 45 s before its 1-minute limit (Slurm checks limits every 30 s, so the warning
  // comes 15 to 45 s into an allocation). The checkpoint interval is long: only the warning
  // makes one.
  const json study = {{"name", "long"},
                      {"measurement", "fixed"},
                      {"base",
                       {{"model", {{"L", 18}}},
                        {"forcing", {{"schedule", "fixed"}, {"F_e", 0.02}, {"duration", 20000}}},
                        {"output", {{"series_every", 10}, {"snapshot_every", 2000}}},
                        {"checkpoint", {{"every_seconds", 600}}}}},
                      {"axes", {{"preparation.seed", {1}}}},
                      {"slurm", {{"time", "1"}, {"signal_seconds", 45}}}};
  fs::create_directories(dir);
  std::ofstream(dir + "/long.json") << study.dump(2);
  std::jthread ref = local_reference(dir + "/local", dir + "/long.json");
  const Outcome o = sweep(dir, "--backend slurm --poll-seconds 1 launch " + dir + "/long.json");
  ref.join();
  ASSERT_EQ(o.rc, 0) << o.output;
  const int restarts = count_of(o.output, "was interrupted from outside");
  EXPECT_GE(restarts, 2) << "the run did not need three allocations:\n" << o.output;
  EXPECT_EQ(count_of(o.output, "wetsweep: started"), restarts + 1) << o.output;
  EXPECT_EQ(compare_runs(dir, dir + "/local"), "");
  // Each allocation but the last checkpointed on the warning and exited 75.
  for (const auto& e : fs::directory_iterator(dir + "/store/wetsweep.sqlite.runs")) {
    if (!fs::exists(e.path() / "result.json")) continue;
    std::ifstream log(e.path() / "worker.log");
    const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_EQ(count_of(text, "wetsim exited 75"), restarts) << text;
    EXPECT_EQ(count_of(text, "wetsim exited 0"), 1) << text;
  }
}

TEST(SlurmDriver, ScancelMidRunIsResumedBySyncFromItsCheckpoint) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_driver", "scancel");
  // ~20 s per run, one at a time: the second waits in the queue when the array is cancelled
  // (a task cancelled while pending "exits" 0 and must not be taken for a finished run).
  const std::string study = write_study(dir, 1500, 1, {{"throttle", 1}});
  std::jthread ref = local_reference(dir + "/local", study);
  Outcome o = sweep(dir, "--backend slurm --detach launch " + study);
  ASSERT_EQ(o.rc, 0) << o.output;
  // A task running with a checkpoint in its folder: then cancel the array (its other task
  // still pending).
  ASSERT_TRUE(wait_for(
      [&] {
        const Outcome q = sh("squeue -h -r -t RUNNING -o '%i %j'");
        if (q.output.find(submission_tag(fs::path(dir) / "store" / "wetsweep.sqlite.runs")) == std::string::npos) {
          return false;
        }
        for (const auto& e : fs::directory_iterator(dir + "/store/wetsweep.sqlite.runs")) {
          if (fs::exists(e.path() / "checkpoint.bin") && !fs::exists(e.path() / "result.json")) {
            return true;
          }
        }
        return false;
      },
      120))
      << sweep(dir, "status").output;
  const std::string array = sh("squeue -h -r -o '%i %j' | grep " +
                               submission_tag(fs::path(dir) / "store" / "wetsweep.sqlite.runs") + " | head -1 | cut -d_ -f1")
                                .output;
  ASSERT_FALSE(array.empty());
  ASSERT_EQ(sh("scancel " + array).rc, 0);
  ASSERT_TRUE(wait_for([&] { return tasks_in_queue(dir) == 0; }, 60));
  o = sweep(dir, "sync");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_GE(count_of(o.output, "ended CANCELLED); going on from its checkpoint at step"), 1)
      << o.output;
  EXPECT_EQ(count_of(o.output, "wetsweep: started"), 2) << "both submitted again:\n" << o.output;
  // sync alone until done.
  int syncs = 1;
  ASSERT_TRUE(wait_for(
      [&] {
        ++syncs;
        return sweep(dir, "sync").output.find("2 done, 0 running") != std::string::npos;
      },
      180))
      << sweep(dir, "status").output;
  ref.join();
  expect_equal_to_local(dir, "tiny");
}

TEST(SlurmDriver, BisectionStudyIsDrivenBySyncCallsAlone) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_driver", "bisection");
  // Two chains at L = 12 (F_s ~ 0.01), two trials per round, whichever backend.
  const json study = wetsim::testing::tiny_bisection_study("bis");
  fs::create_directories(dir);
  std::ofstream(dir + "/bis.json") << study.dump(2);
  std::jthread ref = local_reference(dir + "/local", dir + "/bis.json");
  Outcome o = sweep(dir, "--backend slurm --detach launch " + dir + "/bis.json");
  ASSERT_EQ(o.rc, 0) << o.output;
  int syncs = 0;
  std::string last;
  ASSERT_TRUE(wait_for(
      [&] {
        ++syncs;
        last = sweep(dir, "sync").output;
        return last.find("0 running, 0 waiting") != std::string::npos;
      },
      300))
      << last << sweep(dir, "status").output;
  ref.join();
  EXPECT_GE(syncs, 3) << "a bisection needs rounds: " << last;
  const std::string here = results_csv(dir, "bis"), there = results_csv(dir + "/local", "bis");
  EXPECT_EQ(here, there);
  EXPECT_NE(here.find("0.7,"), std::string::npos) << here;
  EXPECT_EQ(compare_runs(dir, dir + "/local"), "");
}

TEST(SlurmDriver, DriverKilledWithMinus9WhileJobsRunIsRestarted) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_driver", "kill9");
  const std::string study = write_study(dir, 1000, 1);  // ~12 s per run
  std::jthread ref = local_reference(dir + "/local", study);
  const pid_t driver =
      spawn_sweep(dir, {"--backend", "slurm", "--poll-seconds", "0.5", "launch", study});
  ASSERT_TRUE(wait_for([&] { return tasks_in_queue(dir) == 2; }, 60));
  // While it waits, the store is its: a sync from cron says so and does nothing.
  const Outcome cron = sweep(dir, "sync");
  EXPECT_EQ(cron.rc, 0) << cron.output;
  EXPECT_NE(cron.output.find("nothing to do"), std::string::npos) << cron.output;
  ASSERT_EQ(kill(driver, SIGKILL), 0);
  int status = 0;
  waitpid(driver, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(tasks_in_queue(dir), 2) << "the jobs go on without their driver";
  const Outcome o = sweep(dir, "--poll-seconds 0.5 resume");  // the study's backend: slurm
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(count_of(o.output, "wetsweep: finished"), 2) << o.output;
  EXPECT_EQ(count_of(o.output, "wetsweep: started"), 0) << "nothing submitted twice:\n" << o.output;
  ref.join();
  expect_equal_to_local(dir, "tiny");
}

TEST(SlurmDriver, StudyStartedLocallyGoesOnToSlurmAndBack) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_driver", "moves");
  const std::string study = write_study(dir, 600, 2);
  std::jthread ref = local_reference(dir + "/local", study);
  // Locally on one worker until a run has a checkpoint, then Ctrl-C.
  const pid_t driver = spawn_sweep(dir, {"--jobs", "1", "launch", study});
  auto any_checkpoint = [&] {
    if (!fs::exists(dir + "/store/wetsweep.sqlite.runs")) return false;
    for (const auto& e : fs::directory_iterator(dir + "/store/wetsweep.sqlite.runs")) {
      if (fs::exists(e.path() / "checkpoint.bin")) return true;
    }
    return false;
  };
  ASSERT_TRUE(wait_for(any_checkpoint, 60));
  kill(driver, SIGINT);
  int status = 0;
  waitpid(driver, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 75);
  // On to Slurm: submitted, the interrupted run resuming from its checkpoint.
  Outcome o = sweep(dir, "--backend slurm --detach resume");
  ASSERT_EQ(o.rc, 0) << o.output;
  ASSERT_TRUE(wait_for([&] { return tasks_in_queue(dir) > 0; }, 30));
  // Back to local while jobs run: refused, naming them.
  o = sweep(dir, "--backend local resume");
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("still in Slurm jobs"), std::string::npos) << o.output;
  // Cancel them, then local finishes what they left.
  const std::string array = sh("squeue -h -r -o '%i %j' | grep " +
                               submission_tag(fs::path(dir) / "store" / "wetsweep.sqlite.runs") + " | cut -d_ -f1 | sort -u")
                                .output;
  ASSERT_EQ(sh("scancel " + array).rc, 0);
  ASSERT_TRUE(wait_for([&] { return tasks_in_queue(dir) == 0; }, 60));
  o = sweep(dir, "--backend local --jobs 2 resume");
  ASSERT_EQ(o.rc, 0) << o.output;
  ref.join();
  expect_equal_to_local(dir, "tiny");
  const Outcome st = sweep(dir, "status");
  EXPECT_EQ(st.output.find("(on slurm)"), std::string::npos) << st.output;
}

TEST(SlurmDriver, NumericalInstabilityIsNotResubmitted) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_driver", "unstable");
  json j = json::parse(std::ifstream(write_study(dir, 4, 1)));
  j["base"]["numerics"] = {{"dt", 0.05}};  // blows up: wetsim exits 3
  j["axes"] = {{"model.phi", {0.7}}};
  std::ofstream(dir + "/tiny.json") << j.dump();
  const Outcome o = sweep(dir, "--backend slurm --poll-seconds 0.5 launch " + dir + "/tiny.json");
  EXPECT_EQ(o.rc, 1) << o.output;  // some runs failed
  EXPECT_EQ(count_of(o.output, "wetsweep: started"), 1) << o.output;
  const Outcome r = sweep(dir, "results tiny --json");
  const json res = json::parse(r.output.substr(r.output.find('{')));
  ASSERT_EQ(res["runs"].size(), 1u);
  EXPECT_EQ(res["runs"][0]["state"], "failed");
  EXPECT_EQ(res["runs"][0]["attempts"], 1);
  EXPECT_NE(res["runs"][0]["error"].get<std::string>().find("numerical instability at step"),
            std::string::npos)
      << res.dump();
  const Outcome again = sweep(dir, "sync");  // a later sync submits nothing either
  EXPECT_EQ(again.rc, 1) << again.output;
  EXPECT_NE(again.output.find("0 done, 0 running, 0 waiting, 1 failed"), std::string::npos)
      << again.output;
  EXPECT_EQ(tasks_in_queue(dir), 0);
}

}  // namespace
}  // namespace wetsweep
