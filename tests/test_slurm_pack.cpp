// Packed allocations (study key slurm.pack): pilots that run many runs back to back in one
// allocation. On the one-node cluster of the fixture `slurm`: a packed study equals the local
// backend bit for bit in run.h5 with one allocation for all its runs; a run longer than its
// allocation checkpoints at the warning and goes on in the next one, bit for bit; a pilot
// killed with -9 and an allocation cancelled lose nothing but the time since the checkpoints.
// Without Slurm: a pilot leaves a run that would not end before the warning (or starts it with
// --start-late), checkpoints its runs at the warning, and its workers die with it.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "driver/pack/pack_pool.h"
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

std::vector<PilotRecord> pilots_of(const std::string& dir) {
  return PackPool(fs::path(dir) / "store" / "wetsweep.sqlite.runs" / "slurm" / "pool").pilots();
}

std::string pilot_logs(const std::string& dir) {
  return sh("cat " + dir + "/store/wetsweep.sqlite.runs/slurm/pool/logs/*.log").output;
}

TEST(SlurmPack, PackedStudyEqualsTheLocalBackendInOneAllocation) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_pack", "small");
  const std::string study =
      write_study(dir, 30, 3, {{"time", "10"}, {"pack", {{"cpus", 2}, {"idle_seconds", 3}}}});
  std::jthread ref = local_reference(dir + "/local", study);
  const Outcome o = sweep(dir, "--backend slurm --poll-seconds 0.5 launch " + study);
  ref.join();
  ASSERT_EQ(o.rc, 0) << o.output << pilot_logs(dir);
  expect_equal_to_local(dir, "tiny");
  // One allocation ran all six, back to back on its two CPUs.
  int allocations = 0;
  for ([[maybe_unused]] const auto& e :
       fs::directory_iterator(dir + "/store/wetsweep.sqlite.runs/slurm/pool/allocations")) {
    ++allocations;
  }
  EXPECT_EQ(allocations, 1);
  const auto pilots = pilots_of(dir);
  ASSERT_EQ(pilots.size(), 1u) << pilot_logs(dir);
  EXPECT_EQ(pilots[0].runs_started, 6);
  EXPECT_EQ(pilots[0].cpus, 2);
  EXPECT_GT(pilots[0].busy_core_seconds, 0);
  const Outcome st = sweep(dir, "status");
  EXPECT_NE(st.output.find("packed allocations: 1 pilot(s)"), std::string::npos) << st.output;
  EXPECT_NE(st.output.find("done 6, failed 0"), std::string::npos) << st.output;
}

TEST(SlurmPack, RunLongerThanItsAllocationCheckpointsAtTheWarningAndGoesOnBitForBit) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_pack", "chain");
  // About 70 s of work on one core: two allocations at least, each cut short by the warning
  // 45 s before its 1-minute limit. Only the warning makes a checkpoint.
  const json study = {{"name", "long"},
                      {"measurement", "fixed"},
                      {"base",
                       {{"model", {{"L", 18}}},
                        {"forcing", {{"schedule", "fixed"}, {"F_e", 0.02}, {"duration", 12000}}},
                        {"output", {{"series_every", 10}, {"snapshot_every", 2000}}},
                        {"checkpoint", {{"every_seconds", 600}}}}},
                      {"axes", {{"preparation.seed", {1}}}},
                      {"slurm",
                       {{"time", "1"},
                        {"signal_seconds", 45},
                        {"pack", {{"cpus", 1}, {"idle_seconds", 2}}}}}};
  fs::create_directories(dir);
  std::ofstream(dir + "/long.json") << study.dump(2);
  std::jthread ref = local_reference(dir + "/local", dir + "/long.json");
  const Outcome o = sweep(dir, "--backend slurm --poll-seconds 1 launch " + dir + "/long.json");
  ref.join();
  ASSERT_EQ(o.rc, 0) << o.output << pilot_logs(dir);
  EXPECT_EQ(compare_runs(dir, dir + "/local"), "");
  const auto pilots = pilots_of(dir);
  ASSERT_GE(pilots.size(), 2u) << pilot_logs(dir);
  int warned = 0;
  for (const PilotRecord& p : pilots) warned += p.why_ended == "the allocation's warning signal (USR1)";
  EXPECT_EQ(warned, static_cast<int>(pilots.size()) - 1) << pilot_logs(dir);
  EXPECT_EQ(count_of(o.output, "was interrupted from outside"), warned) << o.output;
}

TEST(SlurmPack, APilotKilledOrItsAllocationCancelledLosesOnlyTheTimeSinceTheCheckpoints) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_pack", "kill");
  // Two runs of ~20 s with a checkpoint every 2 s, side by side in one pilot.
  const std::string study =
      write_study(dir, 1500, 1, {{"time", "10"}, {"pack", {{"cpus", 2}, {"idle_seconds", 2}}}});
  std::jthread ref = local_reference(dir + "/local", study);
  const pid_t driver =
      spawn_sweep(dir, {"--backend", "slurm", "--poll-seconds", "0.5", "launch", study});
  const std::string pool = dir + "/store/wetsweep.sqlite.runs/slurm/pool";
  // Both runs claimed by one pilot (other than `not_this`) and checkpointed at least once;
  // that pilot's allocation job.
  auto both_running_with_checkpoints = [&](const std::string& not_this) -> std::string {
    int n = 0;
    std::string job;
    for (const auto& [pilot, run] : PackPool(pool).claims()) {
      const std::string j = pilot.substr(0, pilot.find('.'));
      if (j == not_this) continue;
      job = j;
      n += fs::exists(fs::path(dir) / "store" / "wetsweep.sqlite.runs" / run / "checkpoint.bin");
    }
    return n == 2 ? job : "";
  };
  std::string first;
  ASSERT_TRUE(wait_for([&] { return !(first = both_running_with_checkpoints("")).empty(); }, 120))
      << pilot_logs(dir);
  // kill -9 of the pilot: its workers get SIGTERM and checkpoint; no end is recorded, and the
  // driver finds the claims of a pilot whose allocation has gone.
  // ([w] keeps pkill's own shell out; ^/ keeps srun, which carries the same words, out.)
  ASSERT_EQ(sh("pkill -KILL -f '^/[^ ]*[w]etsweep pilot --pool " + pool + "'").rc, 0);
  std::string second;
  ASSERT_TRUE(
      wait_for([&] { return !(second = both_running_with_checkpoints(first)).empty(); }, 120))
      << pilot_logs(dir);
  std::this_thread::sleep_for(std::chrono::seconds(2));  // wetsim has resumed in both
  // Then scancel of the next allocation: the pilot is told (TERM), its runs checkpoint and
  // end 75.
  ASSERT_EQ(sh("scancel " + second).rc, 0);
  int status = 0;
  ASSERT_TRUE(wait_for([&] { return waitpid(driver, &status, WNOHANG) == driver; }, 300))
      << pilot_logs(dir);
  ref.join();
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << pilot_logs(dir);
  expect_equal_to_local(dir, "tiny");
  const std::string logs = pilot_logs(dir);
  EXPECT_NE(logs.find("signal 15 (scancel or shutdown): asking 2 runs to checkpoint"),
            std::string::npos)
      << logs;
  // Each run: three attempts (the kill, the cancel, the last), each after the first from its
  // checkpoint.
  const Outcome runs = sweep(dir, "results tiny --runs-table --json --history");
  const json table = json::parse(runs.output, nullptr, false);
  ASSERT_TRUE(table.is_array()) << runs.output;
  for (const json& r : table) {
    EXPECT_EQ(r["attempts"], 3) << r.dump();
    // Each attempt: the allocation and node that ran it, as its pilot recorded them (the
    // killed pilot's from its claim and its record).
    const json& h = r["history"];
    ASSERT_EQ(h.size(), 3u) << r.dump();
    EXPECT_EQ(h[0]["job"], first) << r.dump();
    EXPECT_EQ(h[1]["job"], second) << r.dump();
    for (int k : {0, 1, 2}) {
      EXPECT_TRUE(std::regex_match(h[k]["job"].get<std::string>(), std::regex("[0-9]+")))
          << r.dump();
      EXPECT_NE(h[k]["host"], "slurm-pack") << r.dump();
    }
  }
}

// An adaptive plan feeds the pilots while they run: a bisection's rounds go to the pilot of the
// allocation that ran the round before, and the results equal the local backend's.
TEST(SlurmPack, BisectionRoundsFeedTheRunningPilot) {
  expect_cluster_up();
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_pack", "bisection");
  json study = wetsim::testing::tiny_bisection_study("bis");
  study["slurm"] = {{"time", "10"}, {"pack", {{"cpus", 2}, {"idle_seconds", 20}}}};
  fs::create_directories(dir);
  std::ofstream(dir + "/bis.json") << study.dump(2);
  std::jthread ref = local_reference(dir + "/local", dir + "/bis.json");
  const Outcome o = sweep(dir, "--backend slurm --poll-seconds 0.5 launch " + dir + "/bis.json");
  ref.join();
  ASSERT_EQ(o.rc, 0) << o.output << pilot_logs(dir);
  EXPECT_EQ(results_csv(dir, "bis"), results_csv(dir + "/local", "bis"));
  EXPECT_EQ(compare_runs(dir, dir + "/local"), "");
  // Every round's trials ran in the one allocation.
  const auto pilots = pilots_of(dir);
  ASSERT_EQ(pilots.size(), 1u) << pilot_logs(dir);
  const Outcome table = sweep(dir, "results bis --runs-table --json");
  const json runs = json::parse(table.output, nullptr, false);
  ASSERT_TRUE(runs.is_array()) << table.output;
  EXPECT_GE(runs.size(), 6u);  // three rounds or more of two chains
  EXPECT_EQ(pilots[0].runs_started, static_cast<int>(runs.size()));
}

// A pool of one task, and the pilot run by hand (no Slurm): the task is a shell that, like
// wetsim, answers TERM and USR1 by exiting 75, writing `marker` first.
class PilotByHand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = wetsim::testing::fresh_test_dir("slurm_pack", "pilot");
    pool_ = dir_ + "/pool";
    fs::create_directories(dir_ + "/run");
  }
  void offer(double expected_seconds) {
    const std::string worker =
        "trap 'touch " + dir_ + "/marker; exit 75' TERM USR1; sleep 60 & wait";
    WorkerStart w;
    w.run_id = "r1";
    w.dir = dir_ + "/run";
    w.fresh_argv = {"/bin/sh", "-c", worker};
    w.resume_argv = w.fresh_argv;
    PackPool(pool_).offer({w, expected_seconds, ""}, 1);
  }
  pid_t spawn_pilot(const std::string& extra) {
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string cmd = kSweep + " pilot --pool " + pool_ +
                              " --cpus 1 --walltime 60 --signal-seconds 10 " + extra + " > " +
                              dir_ + "/pilot.log 2>&1";
      execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), nullptr);
      _exit(127);
    }
    return pid;
  }
  int wait_exit(pid_t pid) {
    int status = 0;
    EXPECT_TRUE(wait_for([&] { return waitpid(pid, &status, WNOHANG) == pid; }, 30));
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string log() const { return sh("cat " + dir_ + "/pilot.log").output; }
  std::string dir_, pool_;
};

TEST_F(PilotByHand, ARunThatWouldNotEndBeforeTheWarningIsLeftForTheNextAllocation) {
  offer(1000);  // 1000 s; the warning comes 50 s after the pilot starts
  EXPECT_EQ(wait_exit(spawn_pilot("--idle-seconds 1")), 0);
  EXPECT_NE(log().find("leaving run r1 for the next allocation: it needs about 1000 s, and the "
                       "warning comes in 50 s"),
            std::string::npos)
      << log();
  EXPECT_EQ(PackPool(pool_).ready_runs(), std::vector<std::string>{"r1"});
  const auto pilots = PackPool(pool_).pilots();
  ASSERT_EQ(pilots.size(), 1u);
  EXPECT_EQ(pilots[0].runs_started, 0);
  EXPECT_TRUE(pilots[0].ended_at.has_value());
  EXPECT_EQ(pilots[0].why_ended, "nothing it could start for 1 s");
  EXPECT_EQ(choose_for_time_left(-1, 5, false), PilotChoice::kStart);  // no speed known yet
  EXPECT_EQ(choose_for_time_left(5, 5, false), PilotChoice::kStart);
  EXPECT_EQ(choose_for_time_left(6, 5, true), PilotChoice::kStartLate);
}

TEST_F(PilotByHand, StartedLateItCheckpointsAtTheWarningAndTheEndIsRecorded) {
  offer(1000);
  const pid_t pilot = spawn_pilot("--idle-seconds 30 --start-late");
  ASSERT_TRUE(wait_for([&] { return PackPool(pool_).claims().size() == 1; }, 30)) << log();
  ASSERT_TRUE(wait_for([&] { return log().find("started run r1") != std::string::npos; }, 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the worker's trap is set
  ::kill(pilot, SIGUSR1);
  EXPECT_EQ(wait_exit(pilot), 0);
  EXPECT_NE(log().find("though it needs about 1000 s and the warning comes in"),
            std::string::npos)
      << log();
  const auto ends = PackPool(pool_).ends();
  ASSERT_EQ(ends.size(), 1u) << log();
  EXPECT_EQ(ends[0].code, 75);
  EXPECT_FALSE(ends[0].signaled);
  EXPECT_TRUE(PackPool(pool_).claims().empty());
  EXPECT_TRUE(fs::exists(dir_ + "/marker"));
  const auto pilots = PackPool(pool_).pilots();
  ASSERT_EQ(pilots.size(), 1u);
  EXPECT_EQ(pilots[0].why_ended, "the allocation's warning signal (USR1)");
  EXPECT_GT(pilots[0].busy_core_seconds, 0.2);
}

TEST_F(PilotByHand, ItsWorkersGetSigtermWhenThePilotIsKilled) {
  offer(-1);
  const pid_t pilot = spawn_pilot("--idle-seconds 30");
  ASSERT_TRUE(wait_for([&] { return log().find("started run r1") != std::string::npos; }, 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pilot, SIGKILL);
  wait_exit(pilot);
  EXPECT_TRUE(wait_for([&] { return fs::exists(dir_ + "/marker"); }, 10)) << log();
  EXPECT_TRUE(PackPool(pool_).ends().empty());      // nobody recorded it: the driver finds
  EXPECT_EQ(PackPool(pool_).claims().size(), 1u);   // the claim of a pilot that has gone
}

}  // namespace
}  // namespace wetsweep
