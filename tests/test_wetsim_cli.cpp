// wetsim as a user and the driver meet it: exit codes, messages that name the field or the
// file, and resume through the files after an interruption (--interrupt-after-steps, SIGTERM,
// SIGKILL) that ends with exactly the datasets of an uninterrupted run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "shell.h"
#include "small_runs.h"
#include "spec/spec_json.h"

namespace wetsim {
namespace {

namespace fs = std::filesystem;
using testing::fresh_dir;

using testing::Outcome;
using testing::sh;

const std::string kExe = WETSIM_EXE;

std::string write_spec(const std::string& dir, const nlohmann::json& j) {
  const std::string path = dir + "/spec_in.json";
  std::ofstream(path) << j.dump(2);
  return path;
}

// The small ramp of small_runs.h, longer holds so an interruption has something to hit.
nlohmann::json long_ramp(const std::string& integrator, double hold) {
  RunSpec s = testing::small_ramp_spec(integrator);
  for (auto& st : s.forcing.stages) {
    st.hold = hold;
    if (st.initial_hold > 0) st.initial_hold = hold;
  }
  s.checkpoint.every_seconds = 0.05;
  return spec_to_json(s);
}

// The small spec of small_runs.h as one fixed-force trial with an early stop.
RunSpec small_trial(double F_e, double duration) {
  RunSpec s = testing::small_ramp_spec("verlet");
  s.forcing.stages = {testing::fixed_stage(F_e, duration, 5)};
  return s;
}

bool h5py_available() { return sh("/usr/bin/python3 -c 'import h5py'").rc == 0; }

void expect_same_runs(const std::string& a, const std::string& b) {
  const auto ja = nlohmann::json::parse(std::ifstream(a + "/result.json"));
  const auto jb = nlohmann::json::parse(std::ifstream(b + "/result.json"));
  EXPECT_EQ(ja["steps"], jb["steps"]);
  EXPECT_EQ(ja["critical"], jb["critical"]);
  EXPECT_EQ(ja["steps_taken"], jb["steps_taken"]);
  ASSERT_TRUE(h5py_available()) << "no /usr/bin/python3 with h5py (Debian python3-h5py)";
  const Outcome cmp =
      sh("/usr/bin/python3 " TEST_SOURCE_DIR "/h5_compare.py " + a + "/run.h5 " + b + "/run.h5");
  EXPECT_EQ(cmp.rc, 0) << cmp.output;
}

// A result says what made it: result.json's "build" (and progress.json's) names the version,
// the commit and build type `wetsim --version` prints, its compiler and flags, the pair kernel
// that ran (the full kernel with the lanes --version says a run uses) and this host; inspect
// prints it.
TEST(WetsimCli, AResultSaysWhatBuildKernelAndHostMadeIt) {
  const Outcome version = sh(kExe + " --version");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(version.output, m, std::regex(R"(^wetsim (\S+) \(commit (.+), (\w+) build\))")))
      << version.output;
  const std::string number = m[1], commit = m[2], type = m[3];
  ASSERT_TRUE(std::regex_search(version.output, m, std::regex(R"(\ncompiler (.+), flags (.*)\n)")))
      << version.output;
  const std::string compiler = m[1], flags = m[2];
  ASSERT_TRUE(std::regex_search(version.output, m, std::regex(R"(a run uses (avx512|avx2|scalar))")))
      << version.output;
  const std::string lanes = m[1];
  std::array<char, 256> host{};
  ASSERT_EQ(gethostname(host.data(), host.size() - 1), 0);
  for (const std::string kernel : {"half", "full"}) {
    const std::string dir = fresh_dir("cli_build_" + kernel);
    RunSpec s = small_trial(0.03, 20);
    s.numerics.pair_kernel = kernel;
    const Outcome o = sh(kExe + " run " + write_spec(dir, spec_to_json(s)) + " --out " + dir + "/r");
    ASSERT_EQ(o.rc, 0) << o.output;
    for (const char* file : {"result.json", "progress.json"}) {
      const auto b = nlohmann::json::parse(std::ifstream(dir + "/r/" + file))["build"];
      EXPECT_EQ(b["version"], number) << file;
      EXPECT_EQ(b["commit"], commit) << file;
      EXPECT_EQ(b["build_type"], type) << file;
      EXPECT_EQ(b["compiler"], compiler) << file;
      EXPECT_EQ(b["flags"], flags) << file;
      EXPECT_EQ(b["pair_kernel"], kernel == "half" ? "half" : "full-" + lanes) << file;
      EXPECT_EQ(b["host"], std::string(host.data())) << file;
    }
    const Outcome inspect = sh(kExe + " inspect " + dir + "/r");
    EXPECT_NE(inspect.output.find("made by: wetsim " + number + " " + commit), std::string::npos)
        << inspect.output;
  }
}

TEST(WetsimCli, BadSpecNamesTheFieldAndExits2) {
  const std::string dir = fresh_dir("cli_bad");
  nlohmann::json j = {{"model", {{"phi", 0.95}}}};
  Outcome o = sh(kExe + " run " + write_spec(dir, j) + " --out " + dir + "/r");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.output.find("model.phi"), std::string::npos) << o.output;
  j = {{"numerics", {{"skni", 0.3}}}};
  o = sh(kExe + " run " + write_spec(dir, j) + " --out " + dir + "/r");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.output.find("numerics.skni"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(dir + "/r/result.json"));
}

// Progress from the first look at the clock: outside a terminal a line every --progress
// seconds (0: every look, so the count does not depend on the machine's speed), naming the
// phase and, in the forcing, t, F_e and Delta v_y; on a terminal (util-linux `script` gives it
// one) the line is redrawn in place; --quiet prints none. Either way the run's bits are its own.
TEST(WetsimCli, ProgressLinesFromTheFirstSecondOnATerminalOrNot) {
  const std::string dir = fresh_dir("wetsim_progress");
  const std::string spec = write_spec(dir, long_ramp("verlet", 20));
  Outcome o = sh(kExe + " run " + spec + " --out " + dir + "/log --progress 0 2>&1");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("wetsim: preparing: inflating, step 0 (measuring the speed)\n"),
            std::string::npos)
      << o.output.substr(0, 2000);
  const std::regex forcing(R"(wetsim: forcing step [0-9]+/[0-9]+, t = [0-9.]+ tau, F_e = [0-9.e-]+, )"
                           R"(Delta v_y = [-0-9.e+]+, [0-9.e+]+ particle-steps/s, at most [0-9.]+[smh] to go\n)");
  EXPECT_TRUE(std::regex_search(o.output, forcing)) << o.output.substr(0, 2000);
  EXPECT_EQ(o.output.find('\r'), std::string::npos);  // not a terminal: whole lines
  o = sh("script -qec '" + kExe + " run " + spec + " --out " + dir + "/tty' /dev/null");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("\r\033[Kwetsim: preparing: inflating"), std::string::npos)
      << o.output.substr(0, 2000);
  o = sh(kExe + " run " + spec + " --out " + dir + "/quiet --quiet --progress 0 2>&1");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(o.output.find("particle-steps/s"), std::string::npos) << o.output;
  expect_same_runs(dir + "/log", dir + "/quiet");
  expect_same_runs(dir + "/log", dir + "/tty");
}

TEST(WetsimCli, InterruptedAndResumedRunEqualsStraightRun) {
  const std::string dir = fresh_dir("cli_resume");
  for (const std::string integ : {"verlet", "gear5"}) {
    const std::string spec = write_spec(dir, long_ramp(integ, 4));
    const std::string a = dir + "/a_" + integ, b = dir + "/b_" + integ;
    ASSERT_EQ(sh(kExe + " run " + spec + " --out " + a + " --quiet").rc, 0);
    const Outcome stop =
        sh(kExe + " run " + spec + " --out " + b + " --interrupt-after-steps " + "15040 --quiet");
    ASSERT_EQ(stop.rc, 75) << stop.output;
    EXPECT_NE(stop.output.find("--resume"), std::string::npos);
    EXPECT_FALSE(fs::exists(b + "/result.json"));
    const Outcome go = sh(kExe + " run --resume " + b + " --quiet");
    ASSERT_EQ(go.rc, 0) << go.output;
    expect_same_runs(a, b);
  }
}

TEST(WetsimCli, SigtermCheckpointsAndSigkillLosesNothing) {
  const std::string dir = fresh_dir("cli_signals");
  // Holds of 400 tau: the signals at 0.6 and 0.7 s must come before the end, and with holds of
  // 100 the whole run took 0.67 s on a fast machine.
  const std::string spec = write_spec(dir, long_ramp("verlet", 400));
  const std::string a = dir + "/a", t = dir + "/term", k = dir + "/kill";
  ASSERT_EQ(sh(kExe + " run " + spec + " --out " + a + " --quiet").rc, 0);
  // SIGTERM: checkpoint, exit 75.
  Outcome o = sh("timeout --preserve-status -s TERM 0.6 " + kExe + " run " + spec + " --out " + t +
                 " --quiet");
  ASSERT_EQ(o.rc, 75) << o.output;
  ASSERT_EQ(sh(kExe + " run --resume " + t + " --quiet").rc, 0);
  expect_same_runs(a, t);
  // SIGKILL at an arbitrary instant: whatever checkpoint survived is valid, and resuming from
  // it gives the same datasets.
  o = sh("timeout -s KILL 0.7 " + kExe + " run " + spec + " --out " + k + " --quiet");
  ASSERT_NE(o.rc, 0);
  ASSERT_TRUE(fs::exists(k + "/checkpoint.bin")) << "no checkpoint within 0.7 s";
  o = sh(kExe + " run --resume " + k + " --quiet");
  ASSERT_EQ(o.rc, 0) << o.output;
  expect_same_runs(a, k);
}

// One wetsim per run folder: while one runs, a second one there (a resume, or a fresh start)
// exits 4 naming the holder and touches nothing; the first ends as if alone.
TEST(WetsimCli, SecondWetsimInARunFolderIsRefusedNamingTheHolder) {
  const std::string dir = fresh_dir("cli_lock");
  const std::string spec = write_spec(dir, long_ramp("verlet", 100));
  const std::string a = dir + "/a", b = dir + "/b";
  ASSERT_EQ(sh(kExe + " run " + spec + " --out " + a + " --quiet").rc, 0);
  const pid_t first = fork();
  if (first == 0) {
    execl(kExe.c_str(), kExe.c_str(), "run", spec.c_str(), "--out", b.c_str(), "--quiet",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 500 && !fs::exists(b + "/checkpoint.bin"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(fs::exists(b + "/checkpoint.bin"));
  Outcome o = sh(kExe + " run --resume " + b + " --quiet");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find(b + ": another wetsim works in this run folder (wetsim pid " +
                          std::to_string(first)),
            std::string::npos)
      << o.output;
  o = sh(kExe + " run " + spec + " --out " + b + " --quiet");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("another wetsim works in this run folder"), std::string::npos)
      << o.output;
  int status = 0;
  waitpid(first, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  expect_same_runs(a, b);
}

TEST(WetsimCli, ForeignOrCorruptCheckpointIsRefusedNamingTheFile) {
  const std::string dir = fresh_dir("cli_foreign");
  nlohmann::json j1 = long_ramp("verlet", 4), j2 = j1;
  j2["preparation"]["seed"] = 2;
  const std::string r1 = dir + "/r1", r2 = dir + "/r2";
  ASSERT_EQ(sh(kExe + " run " + write_spec(dir, j1) + " --out " + r1 +
               " --interrupt-after-steps 20000 --quiet")
                .rc,
            75);
  ASSERT_EQ(sh(kExe + " run " + write_spec(dir, j2) + " --out " + r2 +
               " --interrupt-after-steps 20000 --quiet")
                .rc,
            75);
  for (const char* f : {"checkpoint.bin", "checkpoint.prev.bin"}) fs::remove(fs::path(r2) / f);
  fs::copy_file(fs::path(r1) / "checkpoint.bin", fs::path(r2) / "checkpoint.bin");
  Outcome o = sh(kExe + " run --resume " + r2 + " --quiet");
  EXPECT_EQ(o.rc, 4);
  EXPECT_NE(o.output.find(r2 + "/checkpoint.bin"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("another run"), std::string::npos) << o.output;
  // inspect verifies the checksum of a good file and flags a damaged one; the folder of an
  // interrupted run is no complete run, but with --partial what it holds verifies.
  o = sh(kExe + " inspect " + r1);
  EXPECT_EQ(o.rc, 4);
  EXPECT_NE(o.output.find("not a complete run folder: result.json missing (it has a checkpoint"),
            std::string::npos)
      << o.output;
  EXPECT_EQ(sh(kExe + " inspect " + r1 + " --partial").rc, 0);
  fs::resize_file(fs::path(r1) / "checkpoint.bin", 100);
  o = sh(kExe + " inspect " + r1 + "/checkpoint.bin");
  EXPECT_EQ(o.rc, 4);
  EXPECT_NE(o.output.find("truncated"), std::string::npos) << o.output;
}

TEST(WetsimCli, TooLargeTimeStepStopsWithExit3AndAdvice) {
  const std::string dir = fresh_dir("cli_unstable");
  nlohmann::json j = long_ramp("verlet", 4);
  j["numerics"]["dt"] = 0.05;
  const Outcome o = sh(kExe + " run " + write_spec(dir, j) + " --out " + dir + "/r --quiet");
  EXPECT_EQ(o.rc, 3) << o.output;
  EXPECT_NE(o.output.find("numerical instability at step"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("try numerics.dt"), std::string::npos) << o.output;
  const auto r = nlohmann::json::parse(std::ifstream(dir + "/r/result.json"));
  EXPECT_EQ(r["status"], "failed");
  EXPECT_EQ(r["exit_code"], 3);
  EXPECT_TRUE(r["outcome"].is_null());  // a failed run found nothing
  EXPECT_TRUE(r["critical"]["F_s"].is_null());
  EXPECT_TRUE(r["steps"].empty());
}

TEST(WetsimCli, ExistingRunFolderIsNotOverwritten) {
  const std::string dir = fresh_dir("cli_exists");
  const std::string spec = write_spec(dir, long_ramp("verlet", 4));
  ASSERT_EQ(sh(kExe + " run " + spec + " --out " + dir + "/r --quiet").rc, 0);
  const Outcome o = sh(kExe + " run " + spec + " --out " + dir + "/r --quiet");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.output.find("already holds this run"), std::string::npos) << o.output;
}

// wetsim run --continue-from: a fixed trial of 2D tau continued from the D-tau trial's
// continuation.bin ends with the run.h5 datasets and result.json of the 2D trial run from the
// start; a spec that differs elsewhere is refused (exit 2); a corrupt continuation state only
// costs time (the run starts from the beginning, with the same result).
// Prepare once per seed: a trial that starts from the stored packing of its preparation (another
// trial of the seed at another force stored it) is bit for bit the trial prepared afresh; a
// damaged packing is named, the trial prepares afresh to the same bits and stores it again.
TEST(WetsimCli, TrialFromThePreparedPackingEqualsTheTrialPreparedAfresh) {
  const std::string dir = fresh_dir("cli_prepared");
  RunSpec s = small_trial(0.012, 30);
  ASSERT_EQ(s.preparation.protocol, "I");
  std::ofstream(dir + "/a.json") << spec_to_json(s).dump(2);
  s.forcing.stages[0].F_e = 0.02;  // another trial of the same seed
  std::ofstream(dir + "/b.json") << spec_to_json(s).dump(2);
  const std::string prepared = dir + "/prepared", fresh = dir + "/fresh";
  ASSERT_EQ(sh(kExe + " run " + dir + "/a.json --out " + fresh + " --quiet").rc, 0);
  ASSERT_EQ(sh(kExe + " run " + dir + "/b.json --out " + dir + "/b --prepared-dir " + prepared).rc,
            0);
  std::vector<fs::path> files;
  for (const auto& f : fs::directory_iterator(prepared)) files.push_back(f.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_NE(files[0].filename().string().find(".prepared.bin"), std::string::npos);
  Outcome o = sh(kExe + " run " + dir + "/a.json --out " + dir + "/a --prepared-dir " + prepared);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("starts from the prepared packing"), std::string::npos) << o.output;
  expect_same_runs(dir + "/a", fresh);
  {
    std::fstream f(files[0], std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(300);
    f.put('\x5a');
  }
  o = sh(kExe + " run " + dir + "/a.json --out " + dir + "/a2 --prepared-dir " + prepared);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find(files[0].filename().string()), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("preparing afresh"), std::string::npos) << o.output;
  expect_same_runs(dir + "/a2", fresh);
  o = sh(kExe + " run " + dir + "/a.json --out " + dir + "/a3 --prepared-dir " + prepared);
  EXPECT_NE(o.output.find("starts from the prepared packing"), std::string::npos) << o.output;
  expect_same_runs(dir + "/a3", fresh);
}

TEST(WetsimCli, ContinuedTrialEqualsTheLongerTrialRunStraight) {
  const std::string dir = fresh_dir("cli_continue");
  RunSpec s = small_trial(0.012, 20);
  const std::string d1 = dir + "/d1", d2 = dir + "/d2", straight = dir + "/straight";
  std::ofstream(dir + "/short.json") << spec_to_json(s).dump(2);
  s.forcing.stages[0].duration = 40;
  std::ofstream(dir + "/long.json") << spec_to_json(s).dump(2);
  ASSERT_EQ(sh(kExe + " run " + dir + "/short.json --out " + d1 + " --quiet").rc, 0);
  ASSERT_TRUE(fs::exists(d1 + "/continuation.bin"));
  Outcome o = sh(kExe + " run " + dir + "/long.json --out " + d2 + " --continue-from " + d1);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("continues " + d1), std::string::npos) << o.output;
  ASSERT_EQ(sh(kExe + " run " + dir + "/long.json --out " + straight + " --quiet").rc, 0);
  expect_same_runs(d2, straight);
  // Not a continuation of d1: another force.
  s.forcing.stages[0].F_e = 0.013;
  std::ofstream(dir + "/other.json") << spec_to_json(s).dump(2);
  o = sh(kExe + " run " + dir + "/other.json --out " + dir + "/d3 --continue-from " + d1);
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("--continue-from"), std::string::npos) << o.output;
  // The state restores but the source's run.h5 is gone: named, and the run starts afresh
  // from a clean engine (not from the half-restored state) to the same result.
  fs::copy(d1, dir + "/d1_no_h5", fs::copy_options::recursive);
  fs::remove(dir + "/d1_no_h5/run.h5");
  o = sh(kExe + " run " + dir + "/long.json --out " + dir + "/d5 --continue-from " + dir +
         "/d1_no_h5");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("running from the start"), std::string::npos) << o.output;
  expect_same_runs(dir + "/d5", straight);
  // A corrupt continuation state: named, and the run starts afresh to the same result.
  {
    std::fstream f(d1 + "/continuation.bin", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x5a');
  }
  o = sh(kExe + " run " + dir + "/long.json --out " + dir + "/d4 --continue-from " + d1);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("continuation.bin"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("running from the start"), std::string::npos) << o.output;
  expect_same_runs(dir + "/d4", straight);
}

}  // namespace
}  // namespace wetsim
