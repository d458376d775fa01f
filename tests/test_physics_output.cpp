// What a physicist sees: the driver's log names each run by its state point, seed and force,
// and says what it found; a fixed-force study's results give per point the runs arrested,
// fluid and undetermined, <Delta v_y> +- its standard error and the median arrest time, the
// same numbers as the per-run table (`results --runs-table`, for pandas); `wetsweep series`
// gives a run's time series as CSV, value for value what run.h5 holds.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "shell.h"
#include "temp_dir.h"

namespace {

using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

const std::string kSweep = WETSWEEP_EXE;
const std::string kSim = WETSIM_EXE;

class FixedForceStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = wetsim::testing::fresh_test_dir("physics_test", "fixed");
    // F_e = 0.003 lies far below F_s ~ 0.013 at L = 12 (arrests), 0.03 far above (flows).
    const json study = {
        {"name", "fx"},
        {"measurement", "fixed"},
        {"base",
         {{"model", {{"L", 12}}},
          {"preparation", {{"inflation_time", 5}}},
          {"forcing",
           {{"schedule", "fixed"}, {"F_e", 0.003}, {"duration", 60}, {"early_stop", true},
            {"arrested_time", 5}}}}},
        {"axes", {{"forcing.F_e", {0.003, 0.03}}, {"preparation.seed", {1, 2, 3}}}}};
    std::ofstream(dir_ + "/fx.json") << study.dump(2);
    launch_ = new Outcome(sh(sweep() + "--jobs 2 launch " + dir_ + "/fx.json"));
  }
  static void TearDownTestSuite() { delete launch_; }
  static std::string sweep() { return kSweep + " --db " + dir_ + "/store/w.sqlite "; }
  static std::string dir_;
  static Outcome* launch_;
};
std::string FixedForceStudy::dir_;
Outcome* FixedForceStudy::launch_ = nullptr;

TEST_F(FixedForceStudy, LogNamesThePointSeedAndForceAndWhatEachRunFound) {
  ASSERT_EQ(launch_->rc, 0) << launch_->output;
  const std::string& log = launch_->output;
  for (const char* seed : {"1", "2", "3"}) {
    EXPECT_NE(log.find(std::string("started phi 0.7 eps 0.01 L 12 seed ") + seed + " F_e 0.003 ("),
              std::string::npos)
        << log;
  }
  EXPECT_NE(log.find("seed 1 F_e 0.003 ("), std::string::npos);
  EXPECT_NE(log.find("): arrested at F_e = 0.003, <Delta v_y> = "), std::string::npos) << log;
  EXPECT_NE(log.find("): fluid at F_e = 0.03, <Delta v_y> = "), std::string::npos) << log;
  EXPECT_EQ(log.find("{}"), std::string::npos) << log;  // no bare point labels
}

TEST_F(FixedForceStudy, ResultsPerPointAreTheRunsTablesNumbers) {
  ASSERT_EQ(launch_->rc, 0) << launch_->output;
  const Outcome rows = sh(sweep() + "results fx --runs-table --json");
  ASSERT_EQ(rows.rc, 0) << rows.output;
  const json runs = json::parse(rows.output);
  ASSERT_EQ(runs.size(), 6u);
  std::map<double, std::vector<json>> by_force;
  for (const json& r : runs) by_force[r["F_e"].get<double>()].push_back(r);
  ASSERT_EQ(by_force.size(), 2u);
  for (const json& r : by_force[0.003]) EXPECT_EQ(r["outcome"], "arrested") << r;
  for (const json& r : by_force[0.03]) EXPECT_EQ(r["outcome"], "fluid") << r;
  for (const json& r : runs) {
    EXPECT_EQ(r["n_disks"], 124) << r;
    EXPECT_GT(r["phi_actual"].get<double>(), 0.6) << r;
    EXPECT_EQ(r["dt"], 0.001) << r;  // the dt the runs took, not the spec's 0 ("derive it")
    EXPECT_EQ(r["state"], "done") << r;
  }
  const Outcome res = sh(sweep() + "results fx --json");
  ASSERT_EQ(res.rc, 0) << res.output;
  int points = 0;
  const json all = json::parse(res.output);  // named: a range-for over a temporary's member dangles
  for (const json& p : all["points"]) {
    const json& f = p.at("fixed_force");
    ASSERT_EQ(f["F_e"].size(), 1u) << p;
    const std::vector<json>& mine = by_force.at(f["F_e"][0].get<double>());
    int arrested = 0;
    double mean = 0;
    std::vector<double> times;
    for (const json& r : mine) {
      arrested += r["outcome"] == "arrested";
      mean += r["dvy"].get<double>() / mine.size();
      if (!r["arrest_time"].is_null()) times.push_back(r["arrest_time"]);
    }
    EXPECT_EQ(f["arrested"], arrested);
    EXPECT_EQ(f["fluid"], static_cast<int>(mine.size()) - arrested);
    EXPECT_EQ(f["undetermined"], 0);
    EXPECT_NEAR(f["dvy_mean"].get<double>(), mean, 1e-15 * std::abs(mean) + 1e-18);
    double ss = 0;
    for (const json& r : mine) ss += std::pow(r["dvy"].get<double>() - mean, 2);
    EXPECT_NEAR(f["dvy_se"].get<double>(), std::sqrt(ss / 2 / 3), 1e-12);
    if (times.empty()) {
      EXPECT_TRUE(f["arrest_time_median"].is_null());
    } else {
      std::sort(times.begin(), times.end());
      EXPECT_EQ(f["arrest_time_median"], times[1]);  // three runs: the middle one
    }
    ++points;
  }
  EXPECT_EQ(points, 2);
  const Outcome table = sh(sweep() + "results fx");
  EXPECT_NE(table.output.find("at F_e 0.003: 3 / 0 / 0, <Delta v_y> "), std::string::npos)
      << table.output;
  EXPECT_NE(table.output.find("at F_e 0.03: 0 / 3 / 0, <Delta v_y> "), std::string::npos)
      << table.output;
  // The CSV prints the digits a value carries: no 0.0030000000000000001.
  const Outcome csv = sh(sweep() + "results fx --runs-table");
  ASSERT_EQ(csv.rc, 0) << csv.output;
  EXPECT_NE(csv.output.find(",arrested,0.003,"), std::string::npos) << csv.output;
  EXPECT_EQ(std::count(csv.output.begin(), csv.output.end(), '\n'), 7) << csv.output;
}

TEST_F(FixedForceStudy, SeriesIsWhatRunH5Holds) {
  ASSERT_EQ(launch_->rc, 0) << launch_->output;
  const json runs = json::parse(sh(sweep() + "results fx --runs-table --json").output);
  const std::string id = runs[0]["run_id"];
  const Outcome s = sh(sweep() + "series " + id.substr(0, 8) + " > " + dir_ + "/series.csv");
  ASSERT_EQ(s.rc, 0) << s.output;
  // h5py reads the file; every value of the CSV must be the dataset's, to the bit.
  const Outcome cmp = sh(
      "/usr/bin/python3 -c 'import csv, sys, h5py, math\n"
      "rows = list(csv.reader(l for l in open(sys.argv[1]) if not l.startswith(\"#\")))\n"
      "f = h5py.File(sys.argv[2], \"r\")\n"
      "head, body = rows[0], rows[1:]\n"
      "assert head[:3] == [\"t\", \"F_e\", \"dvy\"], head\n"
      "for c, name in enumerate(head):\n"
      "    d = f[\"observables/series/\" + name][()]\n"
      "    assert len(d) == len(body), (name, len(d), len(body))\n"
      "    for r, row in enumerate(body):\n"
      "        x = float(row[c])\n"
      "        assert x == d[r] or (math.isnan(x) and math.isnan(d[r])), (name, r, row[c], d[r])\n"
      "print(len(body), \"rows of\", len(head), \"columns equal\")' " +
      dir_ + "/series.csv " + dir_ + "/store/w.sqlite.runs/" + id + "/run.h5");
  EXPECT_EQ(cmp.rc, 0) << cmp.output;
  const Outcome steps = sh(sweep() + "series " + id + " --steps");
  EXPECT_EQ(steps.rc, 0) << steps.output;
  EXPECT_NE(steps.output.find("stage,kind,F_e,t_start,t_end,dvy"), std::string::npos)
      << steps.output;
  const Outcome none = sh(sweep() + "series ffffffff");
  EXPECT_EQ(none.rc, 2) << none.output;
  EXPECT_NE(none.output.find("no run ffffffff"), std::string::npos) << none.output;
}

TEST_F(FixedForceStudy, StatusAndDryRunKnowWhatIsDone) {
  ASSERT_EQ(launch_->rc, 0) << launch_->output;
  const Outcome st = sh(sweep() + "status fx");
  EXPECT_NE(st.output.find("worker time "), std::string::npos) << st.output;
  EXPECT_NE(st.output.find(" spent, nothing left"), std::string::npos) << st.output;
  const Outcome again = sh(sweep() + "launch " + dir_ + "/fx.json --dry-run");
  ASSERT_EQ(again.rc, 0) << again.output;
  EXPECT_NE(again.output.find("6 runs, 6 of them done in "), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("at most 0 of "), std::string::npos) << again.output;
  // Timed at the speed measured now under the current load, the store's own runs' beside it.
  EXPECT_NE(again.output.find("wetsim benches run at once now, under this machine's current load"),
            std::string::npos)
      << again.output;
  EXPECT_NE(again.output.find(" measured over 6 finished run(s) of this store; on "),
            std::string::npos)
      << again.output;
  // A new store: everything is left; timed at the speed given, on the workers given.
  const Outcome fresh = sh(kSweep + " --db " + dir_ + "/new/w.sqlite --jobs 1 launch " + dir_ +
                           "/fx.json --dry-run 1e6");
  ASSERT_EQ(fresh.rc, 0) << fresh.output;
  double total = 0;  // N x planned steps over the listed runs
  std::istringstream lines(fresh.output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string id, disks_word, steps_word;
    double disks = 0, steps = 0;
    if (words >> id >> disks >> disks_word >> steps >> steps_word && disks_word == "disks")
      total += disks * steps;
  }
  EXPECT_GT(total, 0) << fresh.output;
  EXPECT_NE(fresh.output.find("none run yet"), std::string::npos) << fresh.output;
  EXPECT_NE(fresh.output.find(fmt::format("at most {:.3g} of {:.3g} particle-steps left", total,
                                          total)),
            std::string::npos)
      << fresh.output;
  EXPECT_NE(fresh.output.find(fmt::format("(as given) on 1 workers: at most {:.0f}s", total / 1e6)),
            std::string::npos)
      << fresh.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/new/w.sqlite"));  // a dry run writes nothing
}

TEST(PhysicsOutput, WetsimRunEndsWithItsOutcome) {
  const std::string dir = wetsim::testing::fresh_test_dir("physics_test", "run");
  std::ofstream(dir + "/spec.json") << R"({"model": {"L": 12}, "preparation": {"inflation_time": 5},
    "forcing": {"schedule": "ramp", "start": 0.016, "stop": 0.001, "step": 0.005, "hold": 30,
                "initial_hold": 10}})";
  const Outcome o = sh(kSim + " run " + dir + "/spec.json --out " + dir + "/r");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("wetsim: finished: arrested, F_s = 0.0035 in [0.001, 0.006]; "),
            std::string::npos)
      << o.output;
}

}  // namespace
