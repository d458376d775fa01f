// The Slurm backend against a cluster's limits, on the second one-node cluster that the
// fixture `slurm_limited` starts with MaxArraySize 3, MaxJobCount 6 and MinJobAge 5 s in its
// own slurm.conf: the driver reads the limits from the cluster, keeps every array within
// MaxArraySize and the controller's job records below MaxJobCount, says in status what holds
// runs back, waits out a controller that stops answering (backing off, failing nothing), and
// ends with every run done.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "driver/backoff.h"
#include "run_store.h"
#include "shell.h"
#include "slurm_helpers.h"
#include "temp_dir.h"
#include "tiny_study.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

using slurm_testing::kSweep;
using slurm_testing::wait_for;

// The most job records the controller held at once, as squeue -t all lists them (one line per
// array task, as the driver counts them), sampled every 100 ms in a thread until `stop`; the
// listing at the most, with each record's state and times, says what made it if it is too many.
// Only job lines count: while the controller stops, squeue can exit 0 with a line of its own
// among them ("slurm_load_partitions: Unable to contact slurm controller"), which once made
// five records read as six; such a listing is no sample of the queue.
struct RecordWatch {
  std::atomic<bool> stop{false};
  std::atomic<int> most{0};
  std::mutex mutex;
  std::string at_most;  // the listing when `most` was reached, with the time it was taken
  std::jthread thread{[this] {
    while (!stop) {
      const Outcome o = sh("squeue -h -r -t all -o '%i %T %V %S %e' 2>/dev/null");
      static const std::regex kJob(R"(^[0-9]+(_[0-9]+)? \S+ .*$)");
      int n = 0;
      bool listing = o.rc == 0;
      std::istringstream lines(o.output);
      for (std::string line; listing && std::getline(lines, line);) {
        if (line.empty()) continue;
        listing = std::regex_match(line, kJob);
        n += listing;
      }
      if (listing) {
        if (n > most.load()) {
          const std::lock_guard lock(mutex);
          at_most = sh("date +%T.%N").output + o.output;
          most = n;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }};
  std::string listing() {
    const std::lock_guard lock(mutex);
    return at_most;
  }
};

TEST(SlurmLimits, ArraysAndJobsStayWithinTheLimitsAndADeadControllerIsWaitedOut) {
  const std::string dir = wetsim::testing::fresh_test_dir("slurm_limits", "limits");
  const std::string db = dir + "/store/w.sqlite";
  nlohmann::json study = wetsim::testing::tiny_ramp_study("limits", 2);
  study["axes"] = {{"model.phi", {0.68, 0.72}}, {"preparation.seed", {{"from", 1}, {"to", 4}}}};
  std::ofstream(dir + "/limits.json") << study.dump(2);
  RecordWatch watch;
  const pid_t driver = fork();
  if (driver == 0) {
    const std::string log = dir + "/driver.log";
    execl("/bin/sh", "sh", "-c",
          (kSweep + " --db " + db +
           " --backend slurm --poll-seconds 0.5 --backoff-first 1 --backoff-max 4 launch " + dir +
           "/limits.json > " + log + " 2>&1")
              .c_str(),
          nullptr);
    _exit(127);
  }
  auto store_says = [&](const std::function<bool(wetstore::Store&)>& what) {
    if (!fs::exists(db)) return false;
    try {
      auto store = wetstore::Store::open(db);
      return what(*store);
    } catch (const std::exception&) {
      return false;  // not created yet
    }
  };
  // Room for 6 - 1 job records: five runs go, three wait, and the store says why.
  EXPECT_TRUE(wait_for(
      [&] {
        return store_says([](wetstore::Store& s) {
          return read_held(s).find("wait for room in the queue: the controller's MaxJobCount 6") !=
                 std::string::npos;
        });
      },
      60))
      << sh("cat " + dir + "/driver.log").output;
  // The controller goes; the node's jobs go on. The driver cannot read the queue: it backs off.
  ASSERT_EQ(sh("bash " SLURM_SCRIPT " stop-controller " SLURM_DIR).rc, 0);
  EXPECT_TRUE(wait_for(
      [&] {
        return store_says([](wetstore::Store& s) {
          return read_backoff(s, BackoffFrom::kQueue).has_value();
        });
      },
      60))
      << sh("cat " + dir + "/driver.log").output;
  Outcome o = sh(kSweep + " --db " + db + " status");
  EXPECT_NE(o.output.find("the Slurm queue could not be read"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("failed 0"), std::string::npos) << o.output;
  // It comes back; the driver goes on and finishes.
  ASSERT_EQ(sh("bash " SLURM_SCRIPT " start " SLURM_DIR).rc, 0);
  int status = 0;
  ASSERT_TRUE(wait_for([&] { return waitpid(driver, &status, WNOHANG) == driver; }, 400))
      << sh("cat " + dir + "/driver.log").output;
  watch.stop = true;
  const std::string log = sh("cat " + dir + "/driver.log").output;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << log;
  EXPECT_NE(log.find("cannot read the batch system's queue"), std::string::npos) << log;
  o = sh(kSweep + " --db " + db + " status");
  EXPECT_NE(o.output.find("done 8, failed 0"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("held back"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("could not be read"), std::string::npos) << o.output;
  // Every array within MaxArraySize, every run in one; never MaxJobCount records at once.
  int tasks = 0;
  for (const auto& e : fs::directory_iterator(dir + "/store/w.sqlite.runs/slurm")) {
    const std::string list = wetsim::testing::read_file(e.path() / "runs.txt");
    const int n = static_cast<int>(std::count(list.begin(), list.end(), '\n'));
    EXPECT_LE(n, 3) << e.path();
    tasks += n;
  }
  EXPECT_GE(tasks, 8);
  EXPECT_LT(watch.most.load(), 6) << "the queue at its fullest (id state submitted started "
                                     "ended):\n"
                                  << watch.listing() << "\nthe driver's log:\n"
                                  << log;
  EXPECT_GT(watch.most.load(), 0);
}

}  // namespace
}  // namespace wetsweep
