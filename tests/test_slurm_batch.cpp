// A run longer than its Slurm time limit: the batch script the driver writes (slurm_batch.h)
// runs wetsim in its folder with a 1-minute limit; Slurm's warning signal makes wetsim
// checkpoint and exit 75, the run is submitted again (as the driver does) and goes on from its
// own checkpoint. After at least three allocations it ends bit for bit equal to one
// uninterrupted local run: the same steps in result.json and the same run.h5 datasets.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "driver/slurm_batch.h"
#include "shell.h"
#include "temp_dir.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

const std::string kWetsim = WETSIM_EXE;

// Waits until squeue has forgotten the job (it ended); at most `seconds`.
bool wait_until_ended(const std::string& job, int seconds) {
  for (int i = 0; i < 10 * seconds; ++i) {
    const Outcome o = sh("squeue -h -j " + job);
    if (o.rc == 0 && o.output.empty()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

std::string exit_code_of(const std::string& job) {
  const Outcome o = sh("scontrol show job -o " + job);
  const auto at = o.output.find("ExitCode=");
  return at == std::string::npos ? "?" : o.output.substr(at + 9, o.output.find(' ', at) - at - 9);
}

TEST(SlurmBatch, RunAcrossThreeAllocationsEqualsOneUninterruptedRun) {
  // Up: idle, or running another test's jobs (the Slurm tests may run side by side).
  const std::string node = sh("sinfo -h -o %T").output;
  ASSERT_TRUE(node == "idle\n" || node == "mixed\n" || node == "allocated\n")
      << "the cluster is not up (" << node << "; fixture slurm, logs in " << SLURM_DIR << "/log)";
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_batch", "three");
  // About two minutes of work on one core: more than two allocations, each cut short by the
  // warning 45 s before its 1-minute limit (Slurm checks limits every 30 s, so the warning
  // comes 15 to 45 s into an allocation).
  const nlohmann::json spec = {
      {"model", {{"L", 18}}},
      {"forcing", {{"schedule", "fixed"}, {"F_e", 0.02}, {"duration", 20000}}},
      {"output", {{"series_every", 10}, {"snapshot_every", 2000}}},
      {"checkpoint", {{"every_seconds", 600}}}};
  const std::string run = dir + "/run", ref = dir + "/ref";
  fs::create_directories(run);
  std::ofstream(run + "/request.json") << spec.dump();
  std::ofstream(dir + "/ref.json") << spec.dump();
  // The reference on the other core meanwhile (the cluster's node has both; the job takes one).
  std::thread reference([&] {
    EXPECT_EQ(sh(kWetsim + " run " + dir + "/ref.json --out " + ref + " --quiet").rc, 0);
  });

  SlurmOptions opt;
  opt.time_limit = "1";
  opt.signal_seconds = 45;
  SlurmTask task{"wetsim-test",
                 run,
                 1,
                 {kWetsim, "run", run + "/request.json", "--out", run, "--quiet"},
                 {kWetsim, "run", "--resume", run, "--quiet"}};
  std::ofstream(run + "/wetsim.sbatch") << slurm_batch_script(opt, task);
  int allocations = 0, checkpointed = 0;
  while (!fs::exists(run + "/result.json") && allocations < 12) {
    const Outcome o = sh("sbatch --parsable " + run + "/wetsim.sbatch");
    ASSERT_EQ(o.rc, 0) << o.output;
    const std::string job = o.output.substr(0, o.output.find_first_not_of("0123456789"));
    ++allocations;
    ASSERT_TRUE(wait_until_ended(job, 150)) << "job " << job << " did not end";
    const std::string code = exit_code_of(job);
    if (code == "75:0") {
      ++checkpointed;
    } else {
      EXPECT_EQ(code, "0:0") << "allocation " << allocations << " (job " << job << ")";
    }
  }
  reference.join();
  EXPECT_GE(allocations, 3) << "the run did not need three allocations";
  EXPECT_EQ(checkpointed, allocations - 1) << "every allocation but the last checkpoints";
  ASSERT_TRUE(fs::exists(run + "/result.json"));
  const auto a = nlohmann::json::parse(std::ifstream(run + "/result.json"));
  const auto b = nlohmann::json::parse(std::ifstream(ref + "/result.json"));
  EXPECT_EQ(a["steps"], b["steps"]);
  EXPECT_EQ(a["steps_taken"], b["steps_taken"]);
  const Outcome cmp = sh("/usr/bin/python3 " TEST_SOURCE_DIR "/h5_compare.py " + run + "/run.h5 " +
                         ref + "/run.h5");
  EXPECT_EQ(cmp.rc, 0) << cmp.output;
  std::ifstream log(run + "/worker.log");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("resuming"), std::string::npos) << text;
}

}  // namespace
}  // namespace wetsweep
