// The local executor: workers start on free slots, and each worker's end comes back once, by
// its run id, with its exit status or signal; stop_all asks every worker to stop (SIGTERM).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "driver/executor.h"
#include "temp_dir.h"

namespace wetsweep {
namespace {

// Polls until `n` workers have ended (at most ~30 s), by run id.
// One worker of a batch: `argv` run in `dir` (its log is dir/worker.log), on `slots` cores.
WorkerStart one(const std::string& run_id, const std::string& dir,
                const std::vector<std::string>& argv, int slots = 1) {
  std::filesystem::create_directories(dir);
  return {run_id, dir, argv, {"/bin/false"}, false, slots};
}

// The CPUs a process may run on, as /proc/<pid>/status lists them ("0-1", "0").
std::string cpus_allowed(const std::string& status_file) {
  std::ifstream in(status_file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Cpus_allowed_list:", 0) == 0) {
      std::istringstream words(line.substr(18));
      std::string list;
      words >> list;
      return list;
    }
  }
  return "";
}

std::map<std::string, WorkerEnd> wait_for_ends(Executor& ex, std::size_t n) {
  std::map<std::string, WorkerEnd> ends;
  for (int i = 0; i < 3000 && ends.size() < n; ++i) {
    for (const WorkerEnd& e : ex.poll()) {
      EXPECT_FALSE(ends.contains(e.run_id)) << e.run_id << " reported twice";
      ends[e.run_id] = e;
    }
    if (ends.size() < n) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return ends;
}

TEST(LocalExecutor, EndsComeBackByRunWithStatusOrSignal) {
  const std::string dir = wetsim::testing::fresh_test_dir("executor", "ends");
  auto ex = make_local_executor(2);
  ASSERT_EQ(ex->capacity(), 2);
  const auto places = ex->start({one("exits3", dir + "/a", {"/bin/sh", "-c", "exit 3"}),
                                 one("killed", dir + "/b", {"/bin/sh", "-c", "kill -9 $$"})})
                          .places;
  ASSERT_EQ(places.size(), 2u);
  const WorkerPlace a = places[0], b = places[1];
  EXPECT_EQ(a.run_id, "exits3");
  EXPECT_GT(a.pid, 0);
  EXPECT_NE(a.pid, b.pid);
  EXPECT_FALSE(a.host.empty());
  const auto ends = wait_for_ends(*ex, 2);
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_FALSE(ends.at("exits3").signaled);
  EXPECT_EQ(ends.at("exits3").code, 3);
  EXPECT_TRUE(ends.at("killed").signaled);
  EXPECT_EQ(ends.at("killed").code, 9);
  EXPECT_EQ(ex->free_slots(), 2);
  EXPECT_TRUE(ex->poll().empty());  // each end once
}

// A worker is pinned to as many cores as its run has threads; a run with more threads than the
// pool has slots (--jobs 1, numerics.threads 2) is not pinned to one core, where its threads
// would share it, but keeps every core the driver may use.
TEST(LocalExecutor, ARunWithMoreThreadsThanSlotsKeepsEveryCore) {
  const std::string dir = wetsim::testing::fresh_test_dir("executor", "pinning");
  const std::string mine = cpus_allowed("/proc/self/status");
  ASSERT_FALSE(mine.empty());
  auto mask_of = [&](const std::string& name, int slots) {
    auto ex = make_local_executor(1);
    const std::string out = dir + "/" + name + ".mask";
    ex->start({one(name, dir + "/" + name,
                   {"/bin/sh", "-c", "grep Cpus_allowed_list /proc/self/status > " + out}, slots)});
    EXPECT_EQ(wait_for_ends(*ex, 1).at(name).code, 0);
    return cpus_allowed(out);
  };
  const std::string pinned = mask_of("one_thread", 1);
  EXPECT_EQ(pinned.find_first_of(",-"), std::string::npos) << pinned << ": not one core";
  EXPECT_EQ(mask_of("two_threads", 2), mine);
}

TEST(LocalExecutor, StopAllSignalsEveryWorker) {
  const std::string dir = wetsim::testing::fresh_test_dir("executor", "stop");
  auto ex = make_local_executor(2);
  // A worker that, like wetsim, answers SIGTERM with exit 75; it says when its trap is set.
  auto worker = [&](const std::string& name) {
    return std::vector<std::string>{
        "/bin/sh", "-c",
        "trap 'exit 75' TERM; touch " + dir + "/" + name + ".ready; sleep 60 & wait"};
  };
  ex->start({one("one", dir + "/one", worker("one"))});
  ex->start({one("two", dir + "/two", worker("two"))});
  EXPECT_EQ(ex->free_slots(), 0);
  for (int i = 0; i < 3000 && !(std::filesystem::exists(dir + "/one.ready") &&
                                std::filesystem::exists(dir + "/two.ready"));
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ex->stop_all();
  const auto ends = wait_for_ends(*ex, 2);
  ASSERT_EQ(ends.size(), 2u);
  for (const auto& [id, e] : ends) {
    EXPECT_FALSE(e.signaled) << id;
    EXPECT_EQ(e.code, 75) << id;
  }
}

}  // namespace
}  // namespace wetsweep
