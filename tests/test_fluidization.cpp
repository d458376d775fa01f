// F_f by the threshold model (sweep/report/fluidization.h): the ramps' F_f brackets are its
// data, a parent's branches are trials of one packing and never seeds of their own, branches
// that disagree at one force both count, and an interval is statistical only where the
// packings resolve a spread.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "estimate/threshold_fit.h"
#include "report/fluidization.h"

namespace wetsweep {
namespace {

using nlohmann::json;

constexpr double kStep = 0.0005;  // the ramp up's step in F_e

struct StudyRuns {
  std::vector<wetstore::RunRecord> runs;
  std::map<std::string, wetstore::RunResult> results;
  std::map<std::string, wetstore::Branch> branches;

  // A done run whose ramp up stayed arrested at `low` and flowed at `low` + kStep.
  void ramp(const std::string& id, std::int64_t seed, double low,
            wetstore::RunState state = wetstore::RunState::kDone) {
    wetstore::RunRecord r;
    r.run_id = id;
    r.point_json = "P";
    r.seed = seed;
    r.state = state;
    runs.push_back(r);
    wetstore::RunResult res;
    res.run_id = id;
    res.F_f = wetstore::CriticalValue{low + kStep / 2, low, low + kStep};
    results[id] = res;
  }
  // A parent (its F_s ramp, no F_f) and its branches, each a ramp up from its snapshot with
  // its own velocity-noise seed 1, 2, ...
  void parent(const std::string& id, std::int64_t seed, const std::vector<double>& lows) {
    wetstore::RunRecord r;
    r.run_id = id;
    r.point_json = "P";
    r.seed = seed;
    r.state = wetstore::RunState::kDone;
    runs.push_back(r);
    for (std::size_t b = 0; b < lows.size(); ++b) {
      // Appending, not "+": GCC 12's -Wrestrict false positive at -O3 (store_fixture.h).
      const std::string bid = std::string(id).append("_b").append(std::to_string(b));
      ramp(bid, static_cast<std::int64_t>(b) + 1, lows[b]);
      branches[bid] = {bid, id, "../" + id + "/run.h5", -1, static_cast<int>(b)};
    }
  }
  std::vector<ThresholdTrial> trials(const std::set<std::string>& withheld = {}) const {
    const auto by_point = fluidization_trials(runs, results, branches, withheld);
    return by_point.empty() ? std::vector<ThresholdTrial>{} : by_point.at("P");
  }
};

// Eight branches of one packing are one seed: no population interval, its bracket hull said
// as such. (The mean over branches with n = 8 would give a 95 % interval of +-0.0002 here.)
TEST(Fluidization, BranchesOfOneParentAreOnePackingNotEightSeeds) {
  StudyRuns s;
  s.parent("p1", 7, {0.0120, 0.0120, 0.0125, 0.0120, 0.0125, 0.0120, 0.0120, 0.0125});
  const std::vector<ThresholdTrial> trials = s.trials();
  ASSERT_EQ(trials.size(), 16u);
  for (const ThresholdTrial& t : trials) EXPECT_EQ(t.seed, 7);  // the parent's seed
  const json j = fluidization_point_json(trials);
  EXPECT_EQ(j["seeds"], 1);
  EXPECT_FALSE(j["statistical"].get<bool>());
  EXPECT_EQ(j["method"], "brackets");
  EXPECT_NE(j["note"].get<std::string>().find("one seed"), std::string::npos) << j["note"];
  EXPECT_NE(j["note"].get<std::string>().find("F_f"), std::string::npos) << j["note"];
  EXPECT_NE(j["interval"].get<std::string>().find("not a statistical interval"), std::string::npos);
  EXPECT_TRUE(j.contains("F_f") && j.contains("F_f_low") && j.contains("F_f_high"));
}

// Two branches of one packing that disagree at one force (one arrested at 0.0125, the other
// flowed there) are two trials: the contradiction survives, where a repeat of one trajectory
// at one force would be the same trial.
TEST(Fluidization, DisagreeingBranchesBothCountAtOneForce) {
  StudyRuns s;
  s.parent("p1", 1, {0.0120, 0.0125});
  const std::vector<ThresholdTrial> trials = s.trials();
  ASSERT_EQ(trials.size(), 4u);
  EXPECT_EQ(longest_per_force(trials).size(), 4u);
  const std::vector<SeedBracket> b = seed_brackets(trials, 1.0);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].trials, 4);
  EXPECT_EQ(b[0].non_monotone, 1);  // fluid at 0.0125 where the other branch arrested
  EXPECT_DOUBLE_EQ(b[0].low, 0.0125);
}

// Packings over a spread much wider than the ramp's step: the profile-likelihood interval,
// which for exact thresholds is Student's t over the packings (docs/estimating_Fs.md), covers
// the packings' mean; a withheld run and one not done are left out.
TEST(Fluidization, PackingsAcrossASpreadGiveTheStatisticalInterval) {
  StudyRuns s;
  const std::vector<double> z = {-1.53, -0.89, -0.49, -0.16, 0.16, 0.49, 0.89, 1.53};
  const double mu = 0.0150, sigma = 0.0010;
  double mean = 0, ss = 0;
  for (std::size_t k = 0; k < z.size(); ++k) {
    const double theta = mu + sigma * z[k];
    const double low = std::floor(theta / kStep) * kStep;
    s.ramp(std::string("r").append(std::to_string(k)), static_cast<std::int64_t>(k) + 1, low);
    mean += (low + kStep / 2) / z.size();
  }
  for (const auto& [id, r] : s.results) ss += std::pow(r.F_f->estimate - mean, 2);
  s.ramp("withheld", 100, 0.0300);
  s.ramp("running", 101, 0.0010, wetstore::RunState::kRunning);
  const std::vector<ThresholdTrial> trials = s.trials({"withheld"});
  ASSERT_EQ(trials.size(), 16u);
  const json j = fluidization_point_json(trials);
  ASSERT_TRUE(j["statistical"].get<bool>()) << j.dump();
  EXPECT_EQ(j["method"], "profile likelihood");
  EXPECT_EQ(j["seeds"], 8);
  const double low = j["F_f_low"].get<double>(), high = j["F_f_high"].get<double>();
  EXPECT_LT(low, mean);
  EXPECT_GT(high, mean);
  // About the t interval of the bracket midpoints (8 packings: t_7 = 2.365), not the normal's.
  const double t_half = student_t975(7) * std::sqrt(ss / 7 / 8);
  EXPECT_GT(high - low, 2 * 0.8 * t_half);
  EXPECT_LT(high - low, 2 * 1.3 * t_half);
}

}  // namespace
}  // namespace wetsweep
