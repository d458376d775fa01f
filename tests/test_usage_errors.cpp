// No silent success: every command that is asked about something that does not exist, or that
// does not verify, exits non-zero naming it; a usage error exits 2 (never CLI11's 104-109)
// naming the offending word and the nearest valid one; both tools say what they are with
// --version. Each case here passed silently, or exited with another code, before.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "shell.h"
#include "temp_dir.h"
#include "tiny_study.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

const std::string kSim = WETSIM_EXE;
const std::string kSweep = WETSWEEP_EXE;

std::string fresh(const std::string& name) {
  return wetsim::testing::fresh_test_dir("usage_test", name);
}

void expect_says(const Outcome& o, int rc, const std::string& text) {
  EXPECT_EQ(o.rc, rc) << o.output;
  EXPECT_NE(o.output.find(text), std::string::npos) << "wanted: " << text << "\ngot: " << o.output;
}

// One run of 124 disks, about 0.2 s: its study, in `dir`.
std::string one_run_study(const std::string& dir) {
  const json j = wetsim::testing::tiny_ramp_study("one", 2);
  std::ofstream(dir + "/one.json") << j.dump(2);
  return dir + "/one.json";
}

TEST(UsageErrors, VersionSaysWhatWasBuilt) {
  for (const std::string& tool : {kSim, kSweep}) {
    const Outcome o = sh(tool + " --version");
    EXPECT_EQ(o.rc, 0) << o.output;
    EXPECT_TRUE(std::regex_search(o.output, std::regex(R"(^wets(im|weep) \d+\.\d+\.\d+ \(commit )")))
        << o.output;
    EXPECT_TRUE(std::regex_search(o.output, std::regex(R"(commit ([0-9a-f]{12}(-dirty)?|unknown))")))
        << o.output;
    EXPECT_NE(o.output.find(" build)"), std::string::npos) << o.output;
    EXPECT_TRUE(std::regex_search(o.output, std::regex(R"(\ncompiler GNU \d+\.\d+\.\d+, flags .*-O)")))
        << o.output;
  }
  const Outcome sim = sh(kSim + " --version");
  EXPECT_TRUE(std::regex_search(sim.output, std::regex(R"(scalar yes; a run uses (avx512|avx2|scalar))")))
      << sim.output;
}

TEST(UsageErrors, MisspeltCommandsAndOptionsExit2NamingTheNearest) {
  expect_says(sh(kSweep + " staus"), 2, "staus: no such command; did you mean status?");
  expect_says(sh(kSim + " inspct /tmp"), 2, "inspct: no such command; did you mean inspect?");
  expect_says(sh(kSim + " frobnicate"), 2,
              "frobnicate: no such command (commands: run, inspect, spec, series, export, strip, formats, bench)");
  expect_says(sh(kSweep + " --jbos 2 status"), 2, "--jbos: no such option; did you mean --jobs?");
  expect_says(sh(kSweep + " results --jsn x"), 2, "--jsn: no such option; did you mean --json?");
  expect_says(sh(kSweep + " --jobs -1 status"), 2, "--jobs: Value -1 not in range 1 to 4096");
  expect_says(sh(kSweep + " --jobs 0 status"), 2, "--jobs");
  expect_says(sh(kSim + " run"), 2, "wetsim");  // CLI11 said 106 or 109 for these
  // --help is no error
  EXPECT_EQ(sh(kSweep + " --help").rc, 0);
  EXPECT_EQ(sh(kSim + " inspect --help").rc, 0);
}

TEST(UsageErrors, MisspeltKeysAreNamedWithTheKeyMeant) {
  const std::string dir = fresh("keys");
  std::ofstream(dir + "/spec.json") << R"({"forcing": {"schedule": "fixed", "F_e": 0.01, "duraton": 100}})";
  expect_says(sh(kSim + " spec " + dir + "/spec.json"), 2,
              "forcing.duraton: unknown key; did you mean duration?");
  std::ofstream(dir + "/model.json") << R"({"model": {"phii": 0.7}})";
  expect_says(sh(kSim + " spec " + dir + "/model.json"), 2,
              "model.phii: unknown key; did you mean phi?");
  const json study = {{"name", "typo"},
                      {"measurement", "fixed"},
                      {"base", {{"forcing", {{"schedule", "fixed"}, {"F_e", 0.01}, {"duraton", 9}}}}}};
  std::ofstream(dir + "/study.json") << study.dump();
  expect_says(sh(kSweep + " --db " + dir + "/s.sqlite launch " + dir + "/study.json --dry-run"), 2,
              "base.forcing.duraton: unknown key; did you mean duration?");
  std::ofstream(dir + "/top.json") << R"({"name": "t", "measuremnt": "F_s", "base": {}})";
  expect_says(sh(kSweep + " --db " + dir + "/s.sqlite launch " + dir + "/top.json"), 2,
              "measuremnt: unknown key; did you mean measurement?");
  // A study file that cannot be read says why.
  expect_says(sh(kSweep + " --db " + dir + "/s.sqlite launch " + dir + "/nosuch.json"), 2,
              "nosuch.json: cannot read the file: No such file or directory");
  expect_says(sh(kSweep + " --db " + dir + "/s.sqlite launch " + dir), 2,
              "cannot read the file: is a directory");
}

TEST(UsageErrors, WhatIsNotThereIsNamedWithExit2) {
  const std::string dir = fresh("absent");
  const std::string none = dir + "/none.sqlite";
  for (const char* cmd : {"status", "results x", "verify", "collapse x", "resume", "plot x"}) {
    expect_says(sh(kSweep + " --db " + none + " " + cmd), 2, none + ": no such store");
  }
  // An empty store: no study to report on.
  std::ofstream(dir + "/empty.sqlite").close();
  expect_says(sh(kSweep + " --db " + dir + "/empty.sqlite status"), 2, "holds no study");
  // A store with one study: another name is named, with the studies there.
  const std::string store = dir + "/store/wetsweep.sqlite";
  ASSERT_EQ(sh(kSweep + " --db " + store + " --jobs 2 launch " + one_run_study(dir)).rc, 0);
  for (const char* cmd : {"status ne", "results ne", "verify ne", "collapse ne", "resume ne",
                          "plot ne --out " }) {
    expect_says(sh(kSweep + " --db " + store + " " + cmd + (std::string(cmd).ends_with(' ') ? dir : "")),
                2, "no study named");
  }
  expect_says(sh(kSweep + " --db " + store + " status onr"), 2,
              "no study named 'onr'; did you mean one? (studies: one)");
  EXPECT_EQ(sh(kSweep + " --db " + store + " status one").rc, 0);
}

TEST(UsageErrors, RunsFolderElsewhereIsRefusedByReports) {
  const std::string dir = fresh("runs");
  const std::string store = dir + "/store/wetsweep.sqlite";
  ASSERT_EQ(sh(kSweep + " --db " + store + " --jobs 2 launch " + one_run_study(dir)).rc, 0);
  for (const std::string& cmd : std::vector<std::string>{
           "verify", "status", "results one", "collapse one", "plot one --out " + dir + "/fig",
           "report one --out " + dir + "/r"}) {
    expect_says(sh(kSweep + " --db " + store + " --runs " + dir + "/elsewhere " + cmd), 2,
                "--runs " + dir + "/elsewhere: the store " + store + " keeps its run folders in " +
                    store + ".runs");
  }
  const Outcome same = sh(kSweep + " --db " + store + " --runs " + store + ".runs verify");
  expect_says(same, 0, "1 runs checked");
}

TEST(UsageErrors, InspectFailsOnAnythingButACompleteRun) {
  const std::string dir = fresh("inspect");
  fs::create_directories(dir + "/empty");
  expect_says(sh(kSim + " inspect " + dir + "/empty"), 4,
              "not a complete run folder: spec.json, run.h5, result.json missing");
  std::ofstream(dir + "/spec.json") << R"({"model": {"L": 12}, "preparation": {"inflation_time": 5},
    "forcing": {"schedule": "fixed", "F_e": 0.05, "duration": 2}})";
  ASSERT_EQ(sh(kSim + " run " + dir + "/spec.json --out " + dir + "/r --quiet").rc, 0);
  const Outcome good = sh(kSim + " inspect " + dir + "/r");
  expect_says(good, 0, "result.json: OK (checksum verified): done, outcome ");
  json r = json::parse(std::ifstream(dir + "/r/result.json"));
  r.erase("checksum");
  std::ofstream(dir + "/r/result.json") << r.dump(2);
  expect_says(sh(kSim + " inspect " + dir + "/r"), 4, "result.json: no checksum");
  std::ofstream(dir + "/r/result.json") << "{}";
  expect_says(sh(kSim + " inspect " + dir + "/r"), 4, "result.json: no checksum");
  fs::remove(dir + "/r/result.json");
  expect_says(sh(kSim + " inspect " + dir + "/r"), 4, "result.json missing");
}

}  // namespace
