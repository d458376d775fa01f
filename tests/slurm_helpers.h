// What the Slurm tests share (test_slurm_driver, test_slurm_pack, test_slurm_limits): the
// tiny ramp study, the store of a test folder, waits bounded by a deadline, and the comparison
// of every run folder with a local reference, bit for bit in run.h5.
#pragma once

#include <gtest/gtest.h>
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
#include "shell.h"
#include "tiny_study.h"

namespace wetsweep::slurm_testing {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

inline const std::string kSweep = WETSWEEP_EXE;

inline void expect_cluster_up() {
  // Up: idle, or running another test's jobs (the Slurm tests may run side by side).
  const std::string node = sh("sinfo -h -o %T").output;
  ASSERT_TRUE(node == "idle\n" || node == "mixed\n" || node == "allocated\n")
      << "the cluster is not up (" << node << "; fixture slurm, logs in " << SLURM_DIR << "/log)";
}

// Polls `done` every 200 ms for at most `seconds`.
inline bool wait_for(const std::function<bool()>& done, int seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return done();
}

inline std::string db(const std::string& dir) { return dir + "/store/wetsweep.sqlite"; }

inline Outcome sweep(const std::string& dir, const std::string& args) {
  return sh(kSweep + " --db " + db(dir) + " " + args);
}

// wetsweep --db DIR's store ARGS as a child process (not through a shell), so the test can
// signal it.
inline pid_t spawn_sweep(const std::string& dir, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {kSweep, "--db", db(dir)};
  argv.insert(argv.end(), args.begin(), args.end());
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> c;
    for (std::string& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    execv(kSweep.c_str(), c.data());
    _exit(127);
  }
  return pid;
}

// The ramp study of the local CLI tests: 124-132 disks, 2 x `seeds` runs; `hold` sets how
// long each lasts (30: ~0.5 s; 400: several seconds, with a checkpoint every 2 s).
inline std::string write_study(const std::string& dir, double hold, int seeds,
                               const json& slurm = {}) {
  json j = wetsim::testing::transition_ramp_study("tiny", hold, seeds);
  j["base"]["checkpoint"] = {{"every_seconds", 2}};
  if (!slurm.is_null()) j["slurm"] = slurm;
  fs::create_directories(dir);
  const std::string path = dir + "/tiny.json";
  std::ofstream(path) << j.dump(2);
  return path;
}

inline std::string results_csv(const std::string& dir, const std::string& study) {
  const Outcome o = sweep(dir, "results " + study + " --csv");
  EXPECT_EQ(o.rc, 0) << o.output;
  return o.output;
}

// Every run folder of `a`'s store against `b`'s: the same runs, each with the same steps in
// result.json and the same run.h5 datasets; "" if so, else what differs.
inline std::string compare_runs(const std::string& a, const std::string& b) {
  std::string diff;
  int runs = 0;
  for (const auto& e : fs::directory_iterator(a + "/store/wetsweep.sqlite.runs")) {
    const std::string id = e.path().filename();
    if (!std::regex_match(id, std::regex("[0-9a-f]{16}"))) continue;
    ++runs;
    const fs::path other = fs::path(b) / "store" / "wetsweep.sqlite.runs" / id;
    if (!fs::exists(other / "result.json")) {
      diff += id + ": no result.json in " + b + "\n";
      continue;
    }
    const json ra = json::parse(std::ifstream(e.path() / "result.json"));
    const json rb = json::parse(std::ifstream(other / "result.json"));
    if (ra["steps"] != rb["steps"] || ra["critical"] != rb["critical"]) {
      diff += id + ": result.json differs\n";
    }
    const Outcome cmp = sh("/usr/bin/python3 " TEST_SOURCE_DIR "/h5_compare.py " +
                           (e.path() / "run.h5").string() + " " + (other / "run.h5").string());
    if (cmp.rc != 0) diff += id + ": run.h5 differs: " + cmp.output + "\n";
  }
  if (runs == 0) diff += a + ": no run folders\n";
  return diff;
}

// The same study run locally, for reference (in a thread while the cluster works; joined
// however the test ends).
inline std::jthread local_reference(const std::string& dir, const std::string& study) {
  return std::jthread([=] {
    const Outcome o = sh(kSweep + " --db " + db(dir) + " --jobs 1 launch " + study);
    EXPECT_EQ(o.rc, 0) << o.output;
  });
}

// The study `name` in dir's store against the local reference in dir/local: the same
// results and the same run folders.
inline void expect_equal_to_local(const std::string& dir, const std::string& name) {
  EXPECT_EQ(results_csv(dir, name), results_csv(dir + "/local", name));
  EXPECT_EQ(compare_runs(dir, dir + "/local"), "");
}

// This store's tasks in the queue (its submissions' job names carry its tag).
inline int tasks_in_queue(const std::string& dir) {
  const std::string tag = submission_tag(fs::path(dir) / "store" / "wetsweep.sqlite.runs");
  const Outcome o = sh("squeue -h -r -o %j");
  int n = 0;
  for (std::size_t at = o.output.find(tag); at != std::string::npos;
       at = o.output.find(tag, at + 1)) {
    ++n;
  }
  return n;
}

inline int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace wetsweep::slurm_testing
