// --notify (and a study's "notify" key): the user's command hears of a study that finishes, of
// each run that fails, and of a driver on which nothing ended for --notify-stall minutes; the
// event and the study's counts are in its environment; a command that fails is logged and
// changes nothing of the study.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "shell.h"
#include "temp_dir.h"
#include "tiny_study.h"

namespace {

using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

const std::string kSweep = WETSWEEP_EXE;

// Two seeds at the default dt (they finish) and two at dt = 0.05 (numerically unstable:
// they fail with exit 3, which is not retried). `hold` sets how long the good ones run.
std::string write_study(const std::string& dir, double hold, const json& extra = json::object()) {
  json j = wetsim::testing::tiny_ramp_study("nt", hold);
  j["axes"] = {{"preparation.seed", {1, 2}}, {"numerics.dt", {0.001, 0.05}}};
  j.update(extra);
  std::ofstream(dir + "/nt.json") << j.dump(2);
  return dir + "/nt.json";
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

const std::string kRecord =
    "echo \"$WETSWEEP_EVENT $WETSWEEP_STUDY run=$WETSWEEP_RUN done=$WETSWEEP_DONE "
    "failed=$WETSWEEP_FAILED waiting=$WETSWEEP_WAITING\" >> ";

TEST(Notify, FinishedAndEveryFailedRunAreTold) {
  const std::string dir = wetsim::testing::fresh_test_dir("notify_test", "events");
  const Outcome o = sh(kSweep + " --db " + dir + "/s/w.sqlite --jobs 2 --notify '" + kRecord +
                       dir + "/events.txt' launch " + write_study(dir, 2));
  EXPECT_EQ(o.rc, 1) << o.output;  // two runs failed
  const auto events = lines_of(dir + "/events.txt");
  const json runs = json::parse(sh(kSweep + " --db " + dir + "/s/w.sqlite results nt --runs-table --json").output);
  int failed = 0;
  for (const json& r : runs) {
    if (r["state"] != "failed") continue;
    ++failed;
    const std::string id = r["run_id"];
    EXPECT_EQ(std::count_if(events.begin(), events.end(),
                            [&](const std::string& e) {
                              return e.rfind("run_failed nt run=" + id + " ", 0) == 0;
                            }),
              1)
        << id;
  }
  EXPECT_EQ(failed, 2);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back(), "finished nt run= done=2 failed=2 waiting=0");
  EXPECT_EQ(events.size(), 3u);
  // A relaunch with nothing to do tells nothing.
  ASSERT_EQ(sh(kSweep + " --db " + dir + "/s/w.sqlite --notify '" + kRecord + dir +
               "/events.txt' launch " + dir + "/nt.json").rc,
            1);
  EXPECT_EQ(lines_of(dir + "/events.txt").size(), 3u);
}

TEST(Notify, AFailingCommandIsLoggedAndChangesNothing) {
  const std::string dir = wetsim::testing::fresh_test_dir("notify_test", "failing");
  const Outcome o = sh(kSweep + " --db " + dir + "/s/w.sqlite --jobs 2 --notify 'exit 7' launch " +
                       write_study(dir, 2));
  EXPECT_EQ(o.rc, 1) << o.output;
  EXPECT_NE(o.output.find("the notify command for finished of study nt did not succeed "
                          "(notify exited 7"),
            std::string::npos)
      << o.output;
  const Outcome st = sh(kSweep + " --db " + dir + "/s/w.sqlite status nt");
  EXPECT_NE(st.output.find("done 2, failed 2"), std::string::npos) << st.output;
}

TEST(Notify, TheStudysKeyAndAStallAreHeard) {
  const std::string dir = wetsim::testing::fresh_test_dir("notify_test", "stall");
  // Runs of about a second each on one worker (0.8 s on a fast machine); a stall after 0.3 s
  // without an end.
  const std::string study =
      write_study(dir, 200, {{"notify", kRecord + dir + "/events.txt"}});
  const Outcome o =
      sh(kSweep + " --db " + dir + "/s/w.sqlite --jobs 1 --notify-stall 0.005 launch " + study);
  EXPECT_EQ(o.rc, 1) << o.output;
  const auto events = lines_of(dir + "/events.txt");
  EXPECT_TRUE(std::any_of(events.begin(), events.end(),
                          [](const std::string& e) { return e.rfind("stalled nt ", 0) == 0; }))
      << o.output;
  EXPECT_TRUE(!events.empty() && events.back().rfind("finished nt ", 0) == 0);
  // A command of two lines is refused by name.
  std::ofstream(dir + "/bad.json")
      << json{{"name", "bad"}, {"measurement", "F_s"}, {"base", json::object()}, {"notify", "a\nb"}}.dump();
  const Outcome bad = sh(kSweep + " --db " + dir + "/s/w.sqlite launch " + dir + "/bad.json");
  EXPECT_EQ(bad.rc, 2) << bad.output;
  EXPECT_NE(bad.output.find("notify: got"), std::string::npos) << bad.output;
}

}  // namespace
