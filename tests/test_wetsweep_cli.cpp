// wetsweep end to end on tiny studies: a study runs to results; launching it again adds
// nothing; kill -9 of the driver mid-study and resume loses and duplicates no run and ends
// with the results of an uninterrupted study; a worker killed mid-run is retried from its
// checkpoint; Ctrl-C checkpoints and says how to resume; a second driver is refused.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "shell.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using wetsim::testing::Outcome;
using wetsim::testing::sh;

const std::string kSweep = WETSWEEP_EXE;

std::string fresh(const std::string& name) {
  return wetsim::testing::fresh_test_dir("wetsweep_test", name);
}

// Four runs of 124-132 disks; `hold` sets how long each lasts (hold 4: ~0.1 s).
// stop < 0.02 reaches below F_s(L = 12) ~ 0.013, so the runs find a transition.
std::string write_study(const std::string& dir, double hold, double checkpoint_every = 600,
                        double stop = 0.02) {
  const json j = {
      {"name", "tiny"},
      {"measurement", "F_s"},
      {"base",
       {{"model", {{"L", 12}}},
        {"preparation", {{"inflation_time", 5}}},
        {"checkpoint", {{"every_seconds", checkpoint_every}}},
        {"forcing",
         {{"schedule", "ramp"},
          {"start", 0.04},
          {"stop", stop},
          {"stop_at_transition", stop < 0.02},
          {"step", 0.01},
          {"hold", hold},
          {"initial_hold", hold},
          // The old whole-system threshold (1 per tau) at these 124-132 disks: holds this
          // short see too few ruptures for the default 1/280 per disk to tell.
          {"arrest_rupture_rate_per_disk", 1.0 / 128}}}}},
      {"axes", {{"model.phi", {0.68, 0.72}}, {"preparation.seed", {{"from", 1}, {"to", 2}}}}}};
  const std::string path = dir + "/tiny.json";
  std::ofstream(path) << j.dump(2);
  return path;
}

std::string db(const std::string& dir) { return dir + "/store/wetsweep.sqlite"; }

// `wetsweep launch` as a child process (not through a shell), so the test can signal it.
pid_t spawn_launch(const std::string& dir, const std::string& study, int jobs) {
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string store = db(dir), workers = std::to_string(jobs);
    execl(kSweep.c_str(), kSweep.c_str(), "--db", store.c_str(), "--jobs", workers.c_str(),
          "launch", study.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

json results(const std::string& dir) {
  const Outcome o = sh(kSweep + " --db " + db(dir) + " results tiny --json");
  EXPECT_EQ(o.rc, 0) << o.output;
  return json::parse(o.output.substr(o.output.find('{')));
}

// Per run: id, state and the engine's own per-step numbers (bit-exact across interruptions).
std::map<std::string, json> run_table(const std::string& dir) {
  std::map<std::string, json> out;
  const json all = results(dir);
  for (const auto& r : all["runs"]) {
    const std::string id = r["run_id"];
    std::ifstream in(fs::path(dir) / "store" / "wetsweep.sqlite.runs" / id / "result.json");
    const json res = json::parse(in);
    out[id] = {{"state", r["state"]}, {"steps", res["steps"]}, {"critical", res["critical"]}};
  }
  return out;
}

TEST(Wetsweep, SmallStudyEndToEndAndRelaunchAddsNothing) {
  const std::string dir = fresh("e2e");
  // Holds of 45 tau: at phi 0.68 the packing takes longer than 30 tau to arrest even at F = 0
  // since a rupture dissipates eps exactly (issue 13); the end-of-step booking dissipated more.
  const std::string study = write_study(dir, 45, 600, 0.0);
  Outcome o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("4 runs, 4 new"), std::string::npos) << o.output;
  // It ends saying what the study came to and where its answer is.
  EXPECT_NE(o.output.find("wetsweep: study tiny is done: 4 runs finished; its answer: wetsweep "
                          "--db " + db(dir) + " results tiny\n"),
            std::string::npos)
      << o.output;
  const json r = results(dir);
  ASSERT_EQ(r["runs"].size(), 4u);
  for (const auto& run : r["runs"]) EXPECT_EQ(run["state"], "done") << run.dump();
  ASSERT_EQ(r["points"].size(), 2u);  // two phi, seeds averaged
  for (const auto& p : r["points"]) {
    EXPECT_GT(p["Fs_eq15"].get<double>(), 0.0);
    // A ramp's F_s carries its step (0.01) and the seeds' spread: the threshold model over the
    // seeds' ramp brackets is never narrower than a step, and a standard error that the two
    // seeds cannot give (both on one step) is null, not 0.
    ASSERT_TRUE(p.contains("threshold_model")) << p.dump();
    const json& t = p["threshold_model"];
    ASSERT_TRUE(t["F_s"].is_number()) << t.dump();
    EXPECT_GE(t["F_s_high"].get<double>() - t["F_s_low"].get<double>(), 0.01 - 1e-12) << t.dump();
    EXPECT_LE(t["F_s_low"].get<double>(), t["F_s"].get<double>());
    EXPECT_GE(t["F_s_high"].get<double>(), t["F_s"].get<double>());
    EXPECT_TRUE(p["Fs_se"].is_null() || p["Fs_se"].get<double>() > 0) << p.dump();
  }
  o = sh(kSweep + " --db " + db(dir) + " launch " + study);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("4 runs, 0 new"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("0 runs to do"), std::string::npos) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " results tiny");
  // One F_s table: the axes as numbers, how each interval was made, Eq. (15) beside; the mean
  // +- standard error only where asked (--json, --runs-table).
  EXPECT_NE(o.output.find("Eq. (15)"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("fallback: t over 2 seeds' brackets, ramp steps"), std::string::npos)
      << o.output;
  EXPECT_EQ(o.output.find("mean +- standard error over n runs"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("model.phi"), std::string::npos) << o.output;
  {  // a changed definition: the study holds the new runs only, the old ones stay stored
    const std::string other = fresh("e2e_changed");
    write_study(other, 20, 600, 0.0);
    o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + other + "/tiny.json");
    ASSERT_EQ(o.rc, 0) << o.output;
    EXPECT_NE(o.output.find("4 runs, 4 new"), std::string::npos) << o.output;
    EXPECT_EQ(results(dir)["runs"].size(), 4u);
    o = sh(kSweep + " --db " + db(dir) + " launch " + study);  // back: nothing recomputed
    EXPECT_NE(o.output.find("4 runs, 0 new"), std::string::npos) << o.output;
    EXPECT_NE(o.output.find("0 runs to do"), std::string::npos) << o.output;
  }
  o = sh(kSweep + " --db " + db(dir) + " results tiny --csv");
  EXPECT_EQ(o.output.rfind("phi,epsilon,L,n_Fs", 0), 0u) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " status");
  EXPECT_NE(o.output.find("done 4"), std::string::npos) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " collapse tiny");
  EXPECT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("B = "), std::string::npos) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " collapse tiny --json");
  ASSERT_EQ(o.rc, 0) << o.output;
  {  // Both points' two seeds close on one ramp step (complete separation): the threshold
     // model cannot be fitted, and the interval is the t over the two seeds widened over the
     // step (bracketed t): at least t_1 / 2 = 6.35 steps on each side of F_s (0 cuts it
     // below), a 95 % interval that weighs the fit as what two seeds allow.
    const json c = json::parse(o.output);
    EXPECT_EQ(c["fit_B"]["weighting"], "intervals") << c.dump();
    EXPECT_LT(c["fit_B"]["B_low"].get<double>(), c["fit_B"]["B"].get<double>());
    EXPECT_GT(c["fit_B"]["B_high"].get<double>(), c["fit_B"]["B"].get<double>());
    for (const auto& p : c["points"]) {
      EXPECT_EQ(p["source"], "threshold model") << p.dump();
      EXPECT_EQ(p["statistical"], true) << p.dump();
      const double scale = 12 / (8 * 0.01);
      EXPECT_GE(p["y_high"].get<double>() - p["y"].get<double>(), 6.35 * 0.01 * scale) << p.dump();
    }
    for (const auto& p : r["points"]) {
      EXPECT_EQ(p["threshold_model"]["method"], "bracketed t") << p.dump();
    }
    // The bootstrap over seeds beside it: reproducible, its replicates accounted for, and
    // saying what it cannot see.
    // The CSV prints numbers with the digits they carry: none has more than twelve
    // significant digits (F_s L / (8 eps) came out as 1.9687500000000002 before).
    const Outcome csv = sh(kSweep + " --db " + db(dir) + " collapse tiny --csv");
    ASSERT_EQ(csv.rc, 0) << csv.output;
    std::istringstream lines(csv.output);
    int data_lines = 0;
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("tiny,", 0) != 0) continue;
      ++data_lines;
      std::istringstream cells(line);
      for (std::string cell; std::getline(cells, cell, ',');) {
        char* end = nullptr;
        const double v = std::strtod(cell.c_str(), &end);
        if (cell.empty() || *end != '\0') continue;  // not a number
        std::array<char, 64> twelve{};
        std::snprintf(twelve.data(), twelve.size(), "%.12g", v);
        EXPECT_EQ(cell, std::string(twelve.data())) << line;
      }
    }
    EXPECT_EQ(data_lines, 2) << csv.output;
    // The bootstrap stands beside the fit by default (200 replicates), the same every time.
    const json boot = c["fit_B_bootstrap"];
    EXPECT_EQ(boot["replicates"].get<int>() + boot["skipped"].get<int>(), 200) << boot.dump();
    const Outcome b1 = sh(kSweep + " --db " + db(dir) + " collapse tiny --json --bootstrap 40");
    const Outcome b2 = sh(kSweep + " --db " + db(dir) + " collapse tiny --json --bootstrap 40");
    ASSERT_EQ(b1.rc, 0) << b1.output;
    EXPECT_EQ(b1.output, b2.output);
    EXPECT_EQ(json::parse(b1.output)["fit_B_bootstrap"]["replicates"].get<int>() +
                  json::parse(b1.output)["fit_B_bootstrap"]["skipped"].get<int>(),
              40);
    EXPECT_EQ(boot["resampled_points"], 2) << boot.dump();
    if (boot["replicates"].get<int>() > 0) {
      EXPECT_LE(boot["B_low"].get<double>(), boot["B_median"].get<double>());
      EXPECT_LE(boot["B_median"].get<double>(), boot["B_high"].get<double>());
    }
    EXPECT_NE(boot["method"].get<std::string>().find("narrower than the truth"), std::string::npos);
    // two points at two phi: the free fit cannot run, and its parameters are null, not 0
    EXPECT_FALSE(c["fit_free"]["converged"].get<bool>());
    EXPECT_TRUE(c["fit_free"]["B"].is_null()) << c["fit_free"].dump();
  }
  if (sh("/usr/bin/python3 -c 'import h5py, matplotlib'").rc != 0) {
    FAIL() << "no /usr/bin/python3 with h5py and matplotlib (scripts/setup.sh installs them)";
  }
  o = sh(kSweep + " --db " + db(dir) + " plot tiny --out " + dir + "/fig");
  ASSERT_EQ(o.rc, 0) << o.output;
  // A ramp study draws its profiles, Delta v_y(t), the loop and what its axes vary (phi),
  // not a snapshot (Fig. 1 belongs to fixed-force studies unless "figures" asks for it).
  EXPECT_EQ(o.output.find("fig1_snapshot"), std::string::npos) << o.output;
  for (const char* f : {"tiny_fig2_profiles.csv", "tiny_fig3_dvy_vs_t.png",
                        "tiny_fig45_dvy_vs_Fe.png", "tiny_fig7_vs_phi.csv", "tiny_fig9_collapse.png",
                        "tiny_phase_diagram.png"}) {  // two phi with an F_s: a phase diagram
    EXPECT_NE(o.output.find(f), std::string::npos) << f << " not named in: " << o.output;
    EXPECT_GT(fs::file_size(fs::path(dir) / "fig" / f), 100u) << f;
  }
  // Figures for a talk: each PNG has its vector copy, whose text is searchable; the symbols are
  // set as symbols with units, the legends name seeds and phi (never run ids), Figs. 7 and 9
  // draw Eq. (15).
  const auto svg = [&](const std::string& name) {
    std::ifstream in(fs::path(dir) / "fig" / (name + ".svg"));
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "fig")) {
    if (e.path().extension() != ".png") continue;
    ++pngs;
    EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(".svg"))) << e.path();
  }
  EXPECT_GE(pngs, 6);
  const std::string fig3 = svg("tiny_fig3_dvy_vs_t"), fig7 = svg("tiny_fig7_vs_phi");
  EXPECT_NE(fig3.find("seed 1"), std::string::npos);
  EXPECT_NE(fig3.find("\xcf\x84"), std::string::npos);  // t in tau, as the symbol (UTF-8)
  for (const json& run : results(dir)["runs"])
    EXPECT_EQ(fig3.find(run["run_id"].get<std::string>().substr(0, 8)), std::string::npos);
  EXPECT_NE(fig7.find("Eq. (15)"), std::string::npos);
  EXPECT_NE(svg("tiny_fig9_collapse").find("Eq. (15)"), std::string::npos);
  EXPECT_EQ(fig7.find(">phi<"), std::string::npos);  // no ASCII symbol names
}

// On a terminal (util-linux `script` gives one) the status line opens with the study-wide
// share done, of how many runs, and its ETA; the end says the study is done.
TEST(Wetsweep, OnATerminalTheStatusLineSaysTheShareDoneAndItsEta) {
  const std::string dir = fresh("live_line");
  const std::string study = write_study(dir, 4);
  const Outcome o = sh("script -qec '" + kSweep + " --db " + db(dir) + " --jobs 2 launch " + study +
                       "' /dev/null");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_TRUE(std::regex_search(o.output, std::regex(R"(\r\x1b\[K[0-9]+ % of the work of 4 runs, ETA ~)")))
      << o.output;
  EXPECT_NE(o.output.find("wetsweep: study tiny is done: 4 runs finished"), std::string::npos)
      << o.output;
}

// A study with more runs than Fig. 3 draws (30 trials of five bisection chains against its cap
// of 24): every run is in the CSVs of Figs. 2 and 3, Fig. 3 draws each chain's bracket and says
// so on the figure and in the manifest's note, and Fig. 2's profiles are in the centre-of-mass
// frame (a packing arrested as a whole while drifting at v_y = 0.34 sits at 0). The runs are
// written by the script itself with only the datasets the two figures read.
TEST(Figures, MoreRunsThanFig3DrawsAreAllInTheCsvAndTheFigureSaysWhich) {
  const std::string dir = fresh("figures_selection");
  const Outcome o = sh("/usr/bin/python3 " TEST_SOURCE_DIR "/figures_selection_check.py " TEST_SOURCE_DIR
                       "/../studies/figures.py " + dir);
  EXPECT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("figures.py: many_fig3_dvy_vs_t: 10 of 30 runs drawn"), std::string::npos)
      << o.output;
}

// `cmake --install` gives a prefix that works on its own: the installed wetsweep finds the
// installed wetsim beside it and the installed figure script (a marker line added to that copy
// proves which script drew the figures).
TEST(Wetsweep, InstalledPrefixRunsAStudyAndDrawsItsFigures) {
  const std::string dir = fresh("install");
  const std::string prefix = dir + "/prefix";
  Outcome o = sh("cmake --install " WETGRANULAR_BUILD_DIR " --prefix " + prefix);
  ASSERT_EQ(o.rc, 0) << o.output;
  for (const char* f : {"bin/wetsim", "bin/wetsweep", "share/wetgranular/figures.py"}) {
    ASSERT_TRUE(fs::exists(fs::path(prefix) / f)) << f << " not installed: " << o.output;
  }
  const std::string marker = dir + "/drawn_by_installed_script";
  o =
      sh("sed -i '1a import pathlib, os; "
         "pathlib.Path(os.environ[\"WETGRANULAR_TEST_MARK\"]).touch()' " +
         prefix + "/share/wetgranular/figures.py");
  ASSERT_EQ(o.rc, 0) << o.output;
  const std::string sweep = prefix + "/bin/wetsweep --db " + db(dir);
  o = sh(sweep + " --jobs 2 launch " + write_study(dir, 4));
  ASSERT_EQ(o.rc, 0) << o.output;
  o = sh("WETGRANULAR_TEST_MARK=" + marker + " " + sweep + " plot tiny --out " + dir + "/fig");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_TRUE(fs::exists(marker)) << "the figures were not drawn by the installed script";
  EXPECT_GT(fs::file_size(fs::path(dir) / "fig" / "tiny_fig45_dvy_vs_Fe.png"), 100u);
}

TEST(Wetsweep, KillMinusNineOfTheDriverThenResumeLosesNothing) {
  const std::string ref = fresh("ref"), dir = fresh("kill9");
  ASSERT_EQ(sh(kSweep + " --db " + db(ref) + " --jobs 2 launch " + write_study(ref, 150, 0.1)).rc,
            0);
  const std::string study = write_study(dir, 150, 0.1);
  Outcome o =
      sh("timeout -s KILL 1.5 " + kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  EXPECT_NE(o.rc, 0);
  o = sh(kSweep + " --db " + db(dir) + " status");
  EXPECT_EQ(o.output.find("done 4"), std::string::npos) << "the study finished before the kill";
  o = sh(kSweep + " --db " + db(dir) + " --jobs 2 resume");
  ASSERT_EQ(o.rc, 0) << o.output;
  const auto a = run_table(ref), b = run_table(dir);
  ASSERT_EQ(a.size(), 4u);
  EXPECT_EQ(a, b);  // same runs, same states, same per-step numbers and critical forces
}

TEST(Wetsweep, WorkerKilledMidRunIsRetriedFromItsCheckpoint) {
  const std::string ref = fresh("wref"), dir = fresh("wkill");
  ASSERT_EQ(sh(kSweep + " --db " + db(ref) + " --jobs 1 launch " + write_study(ref, 150, 0.1)).rc,
            0);
  const std::string study = write_study(dir, 150, 0.1);
  const pid_t driver = spawn_launch(dir, study, 1);
  // Wait until the first worker has written a checkpoint, then kill it.
  bool killed = false;
  for (int i = 0; i < 1200 && !killed; ++i) {  // up to ~30 s on a loaded machine
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    if (!fs::exists(fs::path(dir) / "store" / "wetsweep.sqlite.runs")) continue;
    for (const auto& e : fs::directory_iterator(fs::path(dir) / "store" / "wetsweep.sqlite.runs")) {
      if (!fs::exists(e.path() / "checkpoint.bin") || fs::exists(e.path() / "result.json"))
        continue;
      // pgrep -f would also match the shell that runs it: ask for the wetsim process by name.
      // The whole run folder, not just the run id: other tests (run by ctest alongside)
      // launch the same tiny study, whose workers carry the same ids in other folders.
      const Outcome pg = sh("pgrep -f '^[^ ]*wetsim run .*" + e.path().string() + "'");
      if (pg.rc != 0) break;
      // Freeze it first, then look again: a stopped worker cannot write result.json, and a
      // zombie (state Z: it already finished) also accepts signals, so neither race can make
      // the kill land on a run that in fact completed.
      const pid_t pid = std::stoi(pg.output);
      if (::kill(pid, SIGSTOP) != 0) break;
      bool stopped = false;  // the stop takes effect when the process is next scheduled
      for (int w = 0; w < 50 && !stopped; ++w) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        stopped =
            sh("cut -d' ' -f3 /proc/" + std::to_string(pid) + "/stat").output.rfind("T", 0) == 0;
      }
      if (stopped && !fs::exists(e.path() / "result.json")) {
        killed = ::kill(pid, SIGKILL) == 0;
      } else {
        ::kill(pid, SIGCONT);
      }
      break;
    }
  }
  int status = 0;
  waitpid(driver, &status, 0);
  ASSERT_TRUE(killed) << "no worker with a checkpoint found";
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const json r = results(dir);
  int retried = 0;
  for (const auto& run : r["runs"]) {
    EXPECT_EQ(run["state"], "done");
    if (run["attempts"] == 2) {
      ++retried;
      const Outcome log =
          sh("cat " + dir + "/store/wetsweep.sqlite.runs/" + run["run_id"].get<std::string>() + "/worker.log");
      EXPECT_NE(log.output.find("resuming"), std::string::npos) << log.output;
      // Both attempts on record: the killed one, ended by a signal with its checkpoint step,
      // and the one that finished.
      const std::string id = run["run_id"];
      const Outcome h = sh(kSweep + " --db " + db(dir) + " history " + id.substr(0, 8) + " --json");
      ASSERT_EQ(h.rc, 0) << h.output;
      const json hist = json::parse(h.output)["history"];
      ASSERT_EQ(hist.size(), 2u) << h.output;
      EXPECT_EQ(hist[0]["attempt"], 1);
      EXPECT_EQ(hist[0]["backend"], "local");
      EXPECT_NE(hist[0]["end_state"], "done") << hist[0];
      EXPECT_GT(hist[0]["step"].get<std::int64_t>(), 0) << hist[0];
      EXPECT_GE(hist[0]["ended_at"].get<double>(), hist[0]["started_at"].get<double>());
      EXPECT_FALSE(hist[0]["reason"].get<std::string>().empty()) << hist[0];
      EXPECT_EQ(hist[1]["end_state"], "done");
      EXPECT_EQ(hist[1]["exit_code"], 0);
      EXPECT_LE(hist[0]["ended_at"].get<double>(), hist[1]["started_at"].get<double>());
      // What made each attempt: the killed one as its progress.json said, the last as its
      // result.json says; one build, so the same record.
      ASSERT_TRUE(hist[0]["build"].is_object()) << hist[0];
      EXPECT_EQ(hist[0]["build"], hist[1]["build"]);
      EXPECT_EQ(hist[1]["build"], json::parse(std::ifstream(dir + "/store/wetsweep.sqlite.runs/" +
                                                            id + "/result.json"))["build"]);
      const Outcome text = sh(kSweep + " --db " + db(dir) + " history " + id.substr(0, 8));
      EXPECT_EQ(std::regex_search(text.output, std::regex("made by: wetsim \\S+ \\S+ \\(")), true)
          << text.output;
    }
  }
  EXPECT_EQ(retried, 1);
  EXPECT_EQ(run_table(ref), run_table(dir));
}

TEST(Wetsweep, CtrlCCheckpointsAndSecondDriverIsRefused) {
  const std::string dir = fresh("sigint");
  const std::string study = write_study(dir, 150, 0.1);
  const pid_t driver = spawn_launch(dir, study, 2);
  // Until the driver holds the lock and has started its workers (a loaded machine is slow).
  for (int i = 0; i < 200; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    std::ifstream lock(db(dir) + ".lock");
    std::string holder;
    std::getline(lock, holder);
    if (holder.find("pid") != std::string::npos &&
        sh("pgrep -f '^[^ ]*wetsim run .*" + dir + "'").rc == 0) {
      break;
    }
  }
  // Until a worker has written a checkpoint (every 0.1 s here): status then says how old it is,
  // from the run folder; the store's step is the previous attempt's until this one ends.
  auto checkpointed = [&] {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(db(dir) + ".runs", ec))
      if (fs::exists(e.path() / "checkpoint.bin")) return true;
    return false;
  };
  for (int i = 0; i < 2000 && !checkpointed(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(checkpointed());
  const Outcome live = sh(kSweep + " --db " + db(dir) + " status");
  EXPECT_TRUE(std::regex_search(live.output, std::regex("running, attempts 1, checkpointed \\d+(\\.\\d)?[smh] ago")))
      << live.output;
  EXPECT_EQ(live.output.find("running, attempts 1, checkpoint at step"), std::string::npos)
      << live.output;
  const Outcome second = sh(kSweep + " --db " + db(dir) + " resume");
  EXPECT_EQ(second.rc, 4) << second.output;
  EXPECT_NE(second.output.find("in use by another driver"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("pid " + std::to_string(driver)), std::string::npos)
      << second.output;
  ::kill(driver, SIGINT);
  int status = 0;
  waitpid(driver, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 75);
  const Outcome st = sh(kSweep + " --db " + db(dir) + " status");
  EXPECT_NE(st.output.find("interrupted"), std::string::npos) << st.output;
  EXPECT_NE(st.output.find("checkpoint at step "), std::string::npos) << st.output;
  // A worker signalled before its first step checkpoints at step 0, which is right; but the
  // runs that had been going must show where their checkpoint stands.
  bool some_progress = false;
  const std::string marker = "interrupted, attempts 1, checkpoint at step ";
  for (std::size_t at = st.output.find(marker); at != std::string::npos;
       at = st.output.find(marker, at + 1)) {
    some_progress = some_progress || std::stoll(st.output.substr(at + marker.size())) > 0;
  }
  EXPECT_TRUE(some_progress) << "no interrupted run with its checkpoint step: " << st.output;
  // The study as a whole: what it cost so far and, at the speed its runs last ran, what is left.
  EXPECT_TRUE(std::regex_search(
      st.output, std::regex(R"(worker time \S+ spent; at most \S+ left at \S+ particle-steps/s per )"
                            R"(worker \(as \d of its unfinished runs last ran\): ETA at most \S+ on )")))
      << st.output;
  const Outcome go = sh(kSweep + " --db " + db(dir) + " resume");
  ASSERT_EQ(go.rc, 0) << go.output;
  const json after = results(dir);
  for (const auto& run : after["runs"]) EXPECT_EQ(run["state"], "done");
}

// A run with numerics.threads = 2 takes both cores of a 2-slot pool: its two runs go one
// after the other, and each reports the threads it ran with.
TEST(Wetsweep, ThreadedRunsTakeAsManySlotsAsThreads) {
  const std::string dir = fresh("threads");
  json j = json::parse(std::ifstream(write_study(dir, 4)));
  j["base"]["numerics"] = {{"threads", 2}};
  j["axes"] = {{"model.phi", {0.7}}, {"preparation.seed", {1, 2}}};
  std::ofstream(dir + "/tiny.json") << j.dump();
  const Outcome o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + dir + "/tiny.json");
  ASSERT_EQ(o.rc, 0) << o.output;
  const json r = results(dir);
  ASSERT_EQ(r["runs"].size(), 2u);
  std::vector<std::pair<double, double>> spans;
  for (const auto& run : r["runs"]) {
    EXPECT_EQ(run["state"], "done") << run.dump();
    spans.emplace_back(run["started_at"].get<double>(), run["finished_at"].get<double>());
    const json res = json::parse(
        std::ifstream(fs::path(dir) / "store" / "wetsweep.sqlite.runs" / run["run_id"].get<std::string>() / "result.json"));
    EXPECT_EQ(res["performance"]["threads"], 2);
  }
  std::sort(spans.begin(), spans.end());
  EXPECT_GE(spans[1].first, spans[0].second) << "the two 2-thread runs overlapped";
}

// With --jobs 1 a two-thread run takes the one slot but is not pinned to one core: wetsim says
// when it may run on fewer cores than its threads, and here it may not (on a machine of two
// cores or more; on one core the warning is right, and expected).
TEST(Wetsweep, ATwoThreadRunUnderJobsOneIsNotHeldToOneCore) {
  const std::string dir = fresh("threads_jobs1");
  json j = json::parse(std::ifstream(write_study(dir, 4)));
  j["base"]["numerics"] = {{"threads", 2}};
  j["axes"] = {{"model.phi", {0.7}}, {"preparation.seed", {1}}};
  std::ofstream(dir + "/tiny.json") << j.dump();
  const Outcome o = sh(kSweep + " --db " + db(dir) + " --jobs 1 launch " + dir + "/tiny.json");
  ASSERT_EQ(o.rc, 0) << o.output;
  const json r = results(dir);
  ASSERT_EQ(r["runs"].size(), 1u);
  std::ifstream in(fs::path(dir) / "store" / "wetsweep.sqlite.runs" /
                   r["runs"][0]["run_id"].get<std::string>() / "worker.log");
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const bool warned = log.find("numerics.threads is 2 but this process may run on 1 core") !=
                      std::string::npos;
  cpu_set_t mine;
  CPU_ZERO(&mine);
  ASSERT_EQ(sched_getaffinity(0, sizeof mine, &mine), 0);
  EXPECT_EQ(warned, CPU_COUNT(&mine) < 2) << log;
}

TEST(Wetsweep, NumericalInstabilityFailsOnceWithTheEnginesMessage) {
  const std::string dir = fresh("unstable");
  json j = json::parse(std::ifstream(write_study(dir, 4)));
  j["base"]["numerics"] = {{"dt", 0.05}};
  j["axes"] = {{"model.phi", {0.7}}};
  std::ofstream(dir + "/tiny.json") << j.dump();
  const Outcome o = sh(kSweep + " --db " + db(dir) + " launch " + dir + "/tiny.json");
  EXPECT_EQ(o.rc, 1) << o.output;  // some runs failed
  const json r = results(dir);
  ASSERT_EQ(r["runs"].size(), 1u);
  const json& run = r["runs"][0];
  EXPECT_EQ(run["state"], "failed");
  EXPECT_EQ(run["attempts"], 1);  // exit 3 would fail again: not retried
  EXPECT_NE(run["error"].get<std::string>().find("numerical instability at step"),
            std::string::npos)
      << run.dump();
  // After the cause is fixed (here: it is not, so it fails again), --retry-failed starts the
  // failed run afresh instead of leaving it failed.
  const Outcome again = sh(kSweep + " --db " + db(dir) + " --retry-failed resume");
  EXPECT_NE(again.output.find("will start again"), std::string::npos) << again.output;
  EXPECT_EQ(results(dir)["runs"][0]["attempts"], 2);
}

TEST(Wetsweep, BadStudyExits2NamingTheField) {
  const std::string dir = fresh("bad");
  std::ofstream(dir + "/bad.json") << R"({"name": "b", "axes": {"model.phi": [0.7, 0.93]}})";
  const Outcome o = sh(kSweep + " --db " + db(dir) + " launch " + dir + "/bad.json");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.output.find("axes.model.phi[1]"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(db(dir)));  // nothing registered
}

// A dead scheduler: sbatch, squeue and scontrol answer as they do when slurmctld is down.
// A launch that returns (--detach) and sync exit 4 naming the tool and what it said, and the
// store keeps the back-off (status shows it); the runs stay pending, and the local backend
// finishes them. A store whose path sbatch could not read is refused by name.
TEST(Wetsweep, DeadSchedulerGivesAClearErrorAndLosesNothing) {
  const std::string dir = fresh("dead_slurm");
  const std::string bin = dir + "/bin";
  fs::create_directories(bin);
  for (const char* tool : {"sbatch", "squeue", "scontrol", "sacct"}) {
    std::ofstream(bin + "/" + tool)
        << "#!/bin/sh\necho \"" << tool
        << ": error: Unable to contact slurm controller (connect failure)\" >&2\nexit 1\n";
    fs::permissions(bin + "/" + tool, fs::perms::owner_all);
  }
  const std::string study = write_study(dir, 4);
  const std::string path = "PATH=" + bin + ":$PATH ";
  const std::string quick = " --backoff-first 0.1 --backoff-max 0.1 ";
  Outcome o = sh(path + kSweep + " --db " + db(dir) + quick + "--backend slurm launch --detach " +
                 study);
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("the Slurm queue could not be read 1 time in a row"), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("squeue exited 1: squeue: error: Unable to contact slurm controller"),
            std::string::npos)
      << o.output;
  o = sh(kSweep + " --db " + db(dir) + " status");
  EXPECT_NE(o.output.find("pending 4, running 0"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("(on slurm)"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("the Slurm queue could not be read"), std::string::npos) << o.output;
  // squeue and scontrol answer (nothing queued), sbatch still cannot submit.
  std::ofstream(bin + "/squeue") << "#!/bin/sh\nexit 0\n";
  std::ofstream(bin + "/scontrol") << "#!/bin/sh\necho 'MaxArraySize            = 1001'\n";
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // past the back-off
  o = sh(path + kSweep + " --db " + db(dir) + quick + " sync");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("Slurm refused submissions 1 time in a row"), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("exited 1: sbatch: error: Unable to contact slurm controller"),
            std::string::npos)
      << o.output;
  o = sh(kSweep + " --db " + db(dir) + " status");
  EXPECT_NE(o.output.find("pending 4, running 0"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("could not be read"), std::string::npos) << o.output;  // it answered
  EXPECT_NE(o.output.find("Slurm refused submissions"), std::string::npos) << o.output;
  // The same study in a folder with a space: refused before anything is submitted.
  const std::string spaced = dir + "/with space";
  fs::create_directories(spaced);
  o = sh(path + kSweep + " --db '" + spaced + "/store/w.sqlite' --backend slurm launch " + study);
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("no spaces, quotes"), std::string::npos) << o.output;
  // Nothing was lost: the local backend runs them all.
  o = sh(kSweep + " --db " + db(dir) + " --backend local --jobs 2 resume");
  EXPECT_EQ(o.rc, 0) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " status");
  EXPECT_NE(o.output.find("done 4, failed 0\n"), std::string::npos) << o.output;
}

// The "slurm" block's values from the command line are checked as the study's are, and a sync
// refuses a study that runs locally.
TEST(Wetsweep, SlurmOptionsFromTheCommandLineAreCheckedByName) {
  const std::string dir = fresh("slurm_flags");
  const std::string study = write_study(dir, 4);
  Outcome o = sh(kSweep + " --db " + db(dir) +
                 " --backend slurm --slurm-time 1 "
                 "--slurm-signal-seconds 90 launch " +
                 study);
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("with the command line's: slurm.signal_seconds: 90 s is not below the "
                          "time limit 1 (60 s)"),
            std::string::npos)
      << o.output;
  o = sh(kSweep + " --db " + db(dir) + " --backend slurm --slurm-partition 'a b' launch " + study);
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("slurm.partition"), std::string::npos) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  ASSERT_EQ(o.rc, 0) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " sync tiny");
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("study tiny runs on the local backend"), std::string::npos) << o.output;
}

// --runs puts the run folders elsewhere than the store (a cluster's shared disk, with the store
// on the driver's local one): the store keeps the place, every command finds them there, and
// another place is refused naming both.
TEST(Wetsweep, RunFoldersLiveWhereTheStoreSays) {
  const std::string dir = fresh("runs_folder");
  const std::string study = write_study(dir, 4);
  const std::string shared = dir + "/shared";
  Outcome o = sh(kSweep + " --db " + db(dir) + " --runs " + shared + " --jobs 2 launch " + study);
  ASSERT_EQ(o.rc, 0) << o.output;
  int folders = 0, beside = 0;
  for (const auto& e : fs::directory_iterator(shared))
    folders += fs::exists(e.path() / "result.json");
  for (const auto& e : fs::directory_iterator(dir + "/store")) beside += fs::is_directory(e.path());
  EXPECT_EQ(folders, 4);
  EXPECT_EQ(beside, 0);
  const json r = results(dir);  // no --runs: the store says where
  ASSERT_EQ(r["runs"].size(), 4u);
  for (const auto& run : r["runs"]) EXPECT_EQ(run["state"], "done") << run.dump();
  // A runs folder that cannot be made (a file is in the way): exit 4 naming it, no crash.
  std::ofstream(dir + "/a_file") << "x";
  o = sh(kSweep + " --db " + dir + "/other/w.sqlite --runs " + dir + "/a_file/runs launch " +
         study);
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find(dir + "/a_file/runs"), std::string::npos) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " --runs " + dir + "/elsewhere resume");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("its run folders are in " + shared), std::string::npos) << o.output;
}

// Every SQL statement binds its values: a study named like an injection is stored, listed,
// reported and drawn like any other, and the tables are all still there. A name with a control
// character is refused by name.
TEST(Wetsweep, StudyNamedLikeAnSqlInjectionIsStoredAndListedLikeAnyOther) {
  const std::string dir = fresh("sql_name");
  const std::string name = "x'); DROP TABLE runs;--";
  json j = json::parse(std::ifstream(write_study(dir, 4)));
  j["name"] = name;
  std::ofstream(dir + "/evil.json") << j.dump();
  Outcome o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + dir + "/evil.json");
  ASSERT_EQ(o.rc, 0) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + write_study(dir, 4));  // "tiny"
  ASSERT_EQ(o.rc, 0) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " status");
  EXPECT_NE(o.output.find("study " + name + ": pending 0, running 0, interrupted 0, done 4"),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("study tiny: pending 0, running 0, interrupted 0, done 4"),
            std::string::npos)
      << o.output;
  o = sh(kSweep + " --db " + db(dir) + " results \"" + name + "\" --json");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(json::parse(o.output.substr(o.output.find('{')))["runs"].size(), 4u);
  o = sh(kSweep + " --db " + db(dir) + " plot \"" + name + "\" --out " + dir + "/fig");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_TRUE(fs::exists(dir + "/fig/x____DROP_TABLE_runs_--_fig2_profiles.png")) << o.output;
  j["name"] = "two\nlines";
  std::ofstream(dir + "/bad.json") << j.dump();
  o = sh(kSweep + " --db " + db(dir) + " launch " + dir + "/bad.json");
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("name: \"two\\nlines\" holds a control character"), std::string::npos)
      << o.output;
}

// `wetsweep verify` checks every run folder against the store: all verify after a clean
// study; then a result.json edited after ingest, a truncated run.h5, another run's spec.json
// and a missing folder are each named, with the run and the file.
TEST(Wetsweep, VerifyNamesEveryRunWhoseFilesDoNotMatchTheStore) {
  const std::string dir = fresh("verify");
  Outcome o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + write_study(dir, 4));
  ASSERT_EQ(o.rc, 0) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " verify");
  EXPECT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("4 runs checked against " + db(dir) + ": 4 verified, 0 failed"),
            std::string::npos)
      << o.output;
  std::vector<std::string> ids;
  const json before = results(dir);
  for (const auto& run : before["runs"]) ids.push_back(run["run_id"]);
  ASSERT_EQ(ids.size(), 4u);
  const fs::path store = fs::path(dir) / "store" / "wetsweep.sqlite.runs";
  // 0: result.json edited (still JSON).
  json r0 = json::parse(std::ifstream(store / ids[0] / "result.json"));
  r0["steps_taken"] = r0["steps_taken"].get<long long>() + 1;
  std::ofstream(store / ids[0] / "result.json") << r0.dump();
  // 1: run.h5 cut in half.
  fs::resize_file(store / ids[1] / "run.h5", fs::file_size(store / ids[1] / "run.h5") / 2);
  // 2: the spec of run 3.
  fs::copy_file(store / ids[3] / "spec.json", store / ids[2] / "spec.json",
                fs::copy_options::overwrite_existing);
  // 3: gone.
  fs::remove_all(store / ids[3]);
  o = sh(kSweep + " --db " + db(dir) + " verify tiny");
  EXPECT_EQ(o.rc, 1) << o.output;
  EXPECT_NE(o.output.find("4 runs checked against " + db(dir) + ": 0 verified, 4 failed"),
            std::string::npos)
      << o.output;
  auto line_of = [&](const std::string& id) {
    const auto at = o.output.find("FAILED " + id);
    return at == std::string::npos ? std::string()
                                   : o.output.substr(at, o.output.find('\n', at) - at);
  };
  EXPECT_NE(line_of(ids[0]).find("result.json: not the result the store ingested"),
            std::string::npos)
      << o.output;
  EXPECT_NE(line_of(ids[1]).find("run.h5"), std::string::npos) << o.output;
  EXPECT_NE(line_of(ids[2]).find("spec.json: the spec is not run " + ids[2] + "'s"),
            std::string::npos)
      << o.output;
  EXPECT_NE(line_of(ids[3]).find("no run folder"), std::string::npos) << o.output;
}

}  // namespace
