// `wetsweep studies` lists what a store holds; `wetsweep forget` removes one study and only
// what is its alone: a run another study shares stays, with its folder and result, and the
// other study's results do not change; --delete-runs removes the forgotten runs' folders,
// after saying how many and how large.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "shell.h"
#include "temp_dir.h"
#include "tiny_study.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

const std::string kSweep = WETSWEEP_EXE;

// Seeds `seeds` of one 124-disk ramp of about 0.2 s each.
std::string study(const std::string& dir, const std::string& name, const json& seeds) {
  json j = wetsim::testing::tiny_ramp_study(name, 2);
  j["axes"] = {{"preparation.seed", seeds}};
  const std::string path = dir + "/" + name + ".json";
  std::ofstream(path) << j.dump(2);
  return path;
}

// launch --register-only puts the runs in the store and starts none; resume runs them.
TEST(StudyAdmin, RegisterOnlyRegistersAndRunsNothingUntilResume) {
  const std::string dir = wetsim::testing::fresh_test_dir("admin_test", "register");
  const std::string s = kSweep + " --db " + dir + "/store/w.sqlite --jobs 2 ";
  Outcome o = sh(s + "launch --register-only " + study(dir, "reg", {1, 2, 3}));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("study reg registered: 3 runs; run it with:"), std::string::npos)
      << o.output;
  o = sh(s + "status reg");
  EXPECT_NE(o.output.find("pending 3, running 0, interrupted 0, done 0, failed 0 (not started: "),
            std::string::npos)
      << o.output;
  int folders = 0;
  for (const auto& e : fs::directory_iterator(dir + "/store/w.sqlite.runs")) folders += e.is_directory();
  EXPECT_EQ(folders, 0);  // no run folder yet
  ASSERT_EQ(sh(s + "resume reg").rc, 0);
  o = sh(s + "status reg");
  EXPECT_NE(o.output.find("done 3, failed 0\n"), std::string::npos) << o.output;
}

TEST(StudyAdmin, ForgetRemovesOnlyWhatIsTheStudysAlone) {
  const std::string dir = wetsim::testing::fresh_test_dir("admin_test", "forget");
  const std::string s = kSweep + " --db " + dir + "/store/w.sqlite --jobs 2 ";
  ASSERT_EQ(sh(s + "launch " + study(dir, "one", {1, 2})).rc, 0);
  ASSERT_EQ(sh(s + "launch " + study(dir, "two", {2, 3})).rc, 0);  // seed 2: the same run
  const Outcome listed = sh(s + "studies --json");
  ASSERT_EQ(listed.rc, 0) << listed.output;
  const json l = json::parse(listed.output);
  ASSERT_EQ(l.size(), 2u);
  for (const json& st : l) {
    EXPECT_EQ(st["runs"], 2) << st;
    EXPECT_EQ(st["done"], 2) << st;
    EXPECT_EQ(st["points"], 1) << st;
    EXPECT_EQ(st["measurement"], "F_s") << st;
  }
  const auto runs_of = [&](const std::string& name) {
    const Outcome r = sh(s + "results " + name + " --json");
    EXPECT_EQ(r.rc, 0) << r.output;
    return json::parse(r.output)["runs"];
  };
  const json one = runs_of("one"), two_before = runs_of("two");
  std::string only_one, shared;
  for (const json& r : one) {
    bool in_two = false;
    for (const json& t : two_before) in_two = in_two || t["run_id"] == r["run_id"];
    (in_two ? shared : only_one) = r["run_id"];
  }
  ASSERT_FALSE(only_one.empty());
  ASSERT_FALSE(shared.empty());

  const Outcome f = sh(s + "forget one");
  EXPECT_EQ(f.rc, 0) << f.output;
  EXPECT_NE(f.output.find("forgot study one: 1 of its 2 runs removed"), std::string::npos)
      << f.output;
  EXPECT_NE(f.output.find("their 1 run folders"), std::string::npos) << f.output;
  EXPECT_TRUE(fs::exists(dir + "/store/w.sqlite.runs/" + only_one));  // on disk until --delete-runs
  EXPECT_EQ(runs_of("two"), two_before);                // the shared run, its result intact
  EXPECT_EQ(sh(s + "verify").rc, 0);
  const Outcome again = sh(s + "forget one");
  EXPECT_EQ(again.rc, 2);
  EXPECT_NE(again.output.find("no study named 'one'"), std::string::npos) << again.output;
  EXPECT_EQ(json::parse(sh(s + "studies --json").output).size(), 1u);

  const Outcome d = sh(s + "forget two --delete-runs");
  EXPECT_EQ(d.rc, 0) << d.output;
  EXPECT_NE(d.output.find("deleting 2 run folders ("), std::string::npos) << d.output;
  EXPECT_FALSE(fs::exists(dir + "/store/w.sqlite.runs/" + shared));
  EXPECT_TRUE(fs::exists(dir + "/store/w.sqlite.runs/" + only_one));  // forgotten without --delete-runs
  const Outcome empty = sh(s + "studies");
  EXPECT_EQ(empty.rc, 2);
  EXPECT_NE(empty.output.find("holds no study"), std::string::npos) << empty.output;
}

// A report reads again only the run folders whose files changed since ingest (their stamp:
// names, sizes, modification times): with an unchanged folder it needs no wetsim at all, a
// touched file sends that one run through wetsim inspect again, and a run that still verifies
// there stays in.
TEST(StudyAdmin, ReportsReadAgainOnlyFoldersThatChanged) {
  const std::string dir = wetsim::testing::fresh_test_dir("admin_test", "stamps");
  const std::string s = kSweep + " --db " + dir + "/store/w.sqlite --jobs 2 ";
  ASSERT_EQ(sh(s + "launch " + study(dir, "one", {1, 2})).rc, 0);
  const Outcome fast = sh(s + "--wetsim /bin/false results one --json");
  EXPECT_EQ(fast.rc, 0) << fast.output;  // no folder was read: nothing was asked of wetsim
  const json runs = json::parse(fast.output)["runs"];
  ASSERT_EQ(runs.size(), 2u);
  const std::string touched = runs[0]["run_id"];
  ASSERT_EQ(sh("touch " + dir + "/store/w.sqlite.runs/" + touched + "/run.h5").rc, 0);
  const Outcome slow = sh(s + "--wetsim /bin/false results one --json");
  EXPECT_EQ(slow.rc, 1) << slow.output;  // that folder is read again, and /bin/false fails it
  const json withheld = json::parse(slow.output.substr(slow.output.find('{')))["withheld"];
  EXPECT_EQ(withheld.size(), 1u) << slow.output;
  EXPECT_TRUE(withheld.contains(touched)) << slow.output;
  EXPECT_EQ(sh(s + "results one").rc, 0);  // with wetsim it verifies: same bytes, new time
  EXPECT_EQ(sh(s + "verify").rc, 0);
}

}  // namespace
