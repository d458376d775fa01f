// Do the F_s intervals mean what they say? The fake worker of synthetic_thresholds.h (a known
// F_s and sigma, no simulation) answers the trials that the real planners ask for: per-seed
// bisection (bisection_plan.h's first_trials and next_trials) and the sequential design
// (design_step.h); the real estimator (threshold_fit.h) then gives F_s's 95 % interval, and
// over many synthetic studies that interval must cover the true F_s in 93-97 % of them.
// WETSWEEP_COVERAGE_STUDIES sets the studies per case (default 200, seconds per case);
// studies/fs_estimate/coverage.sh runs 2000 per case and prints the table.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <string>
#include <tuple>

#include "estimate/threshold_fit.h"
#include "plans/bisection_plan.h"
#include "plans/design_step.h"
#include "plans/point_trials.h"
#include "run_store.h"
#include "shell.h"
#include "step_gate.h"
#include "synthetic_thresholds.h"
#include "temp_dir.h"

namespace wetsweep {
namespace {

constexpr double kLow = 0.6, kHigh = 1.6, kTolerance = 0.05, kDuration = 1000;

int studies_per_case() {
  const char* v = std::getenv("WETSWEEP_COVERAGE_STUDIES");
  return v ? std::max(1, std::atoi(v)) : 200;
}

struct Bracket {
  double low = kLow, high = kHigh, tolerance = kTolerance, duration = kDuration;
};

// One seed's bisection chain, as bisection_plan.h plans it, one trial per round.
void bisection_chain(const synthetic::Law& law, std::uint64_t study, int seed, const Bracket& b,
                     std::vector<ThresholdTrial>& all) {
  std::vector<double> arrested, fluid;
  std::vector<double> next = first_trials(b.low, b.high, b.tolerance, 1);
  for (int round = 0; round < 12 && !next.empty(); ++round) {
    for (double F : next) {
      const ThresholdTrial t = synthetic::run_trial(law, study, seed, F, b.duration);
      all.push_back(t);
      (t.arrested && t.arrest_time <= b.duration ? arrested : fluid).push_back(F);
    }
    const BisectionStep s = next_trials(arrested, fluid, b.tolerance, 1);
    if (s.closed) break;
    next = s.next;
  }
}

std::vector<ThresholdTrial> bisection_study(const synthetic::Law& law, std::uint64_t study,
                                            int seeds, const Bracket& b = {}) {
  std::vector<ThresholdTrial> all;
  for (int seed = 1; seed <= seeds; ++seed) bisection_chain(law, study, seed, b, all);
  return all;
}

std::vector<ThresholdTrial> run_design(const synthetic::Law& law, std::uint64_t study,
                                       const DesignSettings& s, int slots) {
  std::vector<ThresholdTrial> done;
  for (int round = 0; round < 400; ++round) {
    const DesignStep step = next_design_trials(done, {}, s, slots);
    if (step.finished || step.next.empty()) break;
    for (const PlannedTrial& p : step.next) {
      done.push_back(synthetic::run_trial(law, study, p.seed, p.F, s.duration));
    }
  }
  return done;
}

struct Coverage {
  int studies = 0, covered = 0, no_estimate = 0, noise_fitted = 0;
  double trials = 0, width = 0;
  double rate() const { return static_cast<double>(covered) / studies; }
};

// Per-seed bisection twice over, on two grids (as when a study's chains and another's trials
// of the same packings are pooled): each chain alone is monotone, the pool is not wherever a
// seed's verdicts are noisy.
std::vector<ThresholdTrial> pooled_bisection_study(const synthetic::Law& law, std::uint64_t study,
                                                   int seeds) {
  std::vector<ThresholdTrial> all = bisection_study(law, study, seeds);
  const std::vector<ThresholdTrial> other =
      bisection_study(law, study, seeds, {kLow + 0.3 * kTolerance, kHigh - 0.4 * kTolerance});
  all.insert(all.end(), other.begin(), other.end());
  return all;
}

enum class Planner { kBisection, kPooledBisection };

Coverage measure(Planner planner, int seeds, double sigma, std::uint64_t salt, double noise = 0,
                 bool fit_noise = true, int studies = 0) {
  const synthetic::Law law{1.0, sigma, 0, noise};
  Coverage c;
  FitOptions fast;
  fast.sigma_interval = false;
  fast.within_seed_noise = fit_noise;
  const int n = studies > 0 ? studies : studies_per_case();
  for (int k = 0; k < n; ++k) {
    const std::uint64_t study = salt * 1000003ULL + k;
    const auto trials = planner == Planner::kPooledBisection
                            ? pooled_bisection_study(law, study, seeds)
                            : bisection_study(law, study, seeds);
    const ThresholdEstimate e = estimate_threshold(trials, kDuration, fast);
    ++c.studies;
    c.trials += trials.size();
    c.noise_fitted += e.noise_fitted;
    if (!e.has_estimate) {
      ++c.no_estimate;
      continue;
    }
    c.width += e.Fs_high - e.Fs_low;
    c.covered += e.Fs_low <= law.Fs && law.Fs <= e.Fs_high;
  }
  c.trials /= n;
  c.width /= std::max(1, n - c.no_estimate);
  std::cout << fmt::format(
      "coverage {:9} seeds {} sigma/tol {:5.2f} noise/tol {:4.2f}: {:4d}/{:4d} = {:5.1f} % (no "
      "estimate {}, noise fitted {}), mean trials {:5.1f}, mean width {:.4f} F_s\n",
      planner == Planner::kPooledBisection ? "pooled" : "bisection",
      seeds, sigma / kTolerance, noise / kTolerance, c.covered, c.studies, 100 * c.rate(),
      c.no_estimate, c.noise_fitted, c.trials, c.width);
  return c;
}

// The band the issue asks for, widened by the binomial noise of n studies when n is small
// (at 200 studies one standard error is 1.5 %); at 2000 it is 93-97 % nearly exactly.
void expect_nominal(const Coverage& c) {
  const double se = std::sqrt(0.95 * 0.05 / c.studies);
  const double slack = std::max(0.0, 2.5 * se - 0.02);
  EXPECT_GE(c.rate(), 0.93 - slack);
  EXPECT_LE(c.rate(), 0.97 + slack);
  EXPECT_EQ(c.no_estimate, 0);
}

class CoverageCase : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(CoverageCase, IntervalCoversTheTrueFsAtTheNominalRate) {
  const auto [seeds, sigma] = GetParam();
  const Coverage c = measure(Planner::kBisection, seeds, sigma,
                             17 + seeds + static_cast<std::uint64_t>(1000 * sigma));
  if (sigma < kTolerance) {
    // Per-seed bisection with sigma far below its tolerance closes every seed on the same
    // bracket, and the interval is never narrower than a bracket all seeds share: it then
    // covers F_s nearly always (conservative by that rule, not by the fit).
    EXPECT_GE(c.rate(), 0.97);
    EXPECT_EQ(c.no_estimate, 0);
  } else {
    expect_nominal(c);
  }
}

// Two seeds: the t-calibrated cutoff (n log(1 + t_1^2) = 10.2 for n = 2) widens the interval
// so far that it over-covers; the coverage reached is printed for the notes.
TEST(Coverage, TwoSeedsIntervalIsWideAndCovers) {
  const Coverage c = measure(Planner::kBisection, 2, 4 * kTolerance, 2);
  EXPECT_GE(c.rate(), 0.93);
  EXPECT_EQ(c.no_estimate, 0);
}

// Seeds whose verdicts are noisy near their thresholds. One bisection chain per seed is
// monotone whatever the noise (it never tries below an arrested or above a fluid force) and
// sigma absorbs it; two chains per seed pooled contradict each other. With the noise w = 2
// sigma (contradictions as wide as twice the spread over seeds) the constant lapse alone reads
// each contradiction as a wrong verdict and its interval under-covers (88-92 % at 200 studies,
// studies/fs_estimate/NOTES.md); the fitted noise (noisy_likelihood.h) must cover. Its fits
// cost about 0.1 s each, so ctest runs half the studies of the other cases (the binomial slack
// widens accordingly); coverage.sh runs the full number.
TEST(Coverage, NoisySeedsPooledOverTwoChainsCoverWithTheFittedNoise) {
  for (int seeds : {4, 8}) {
    const int n = std::max(1, studies_per_case() / 2);
    const double sigma = 0.5 * kTolerance, noise = kTolerance;
    const Coverage fitted =
        measure(Planner::kPooledBisection, seeds, sigma, 31 + seeds, noise, true, n);
    const Coverage lapse =
        measure(Planner::kPooledBisection, seeds, sigma, 31 + seeds, noise, false, n);
    const double se = std::sqrt(0.95 * 0.05 / n), slack = std::max(0.0, 2.5 * se - 0.02);
    EXPECT_GE(fitted.rate(), 0.93 - slack);
    EXPECT_EQ(fitted.no_estimate, 0);
    EXPECT_GT(fitted.noise_fitted, n / 2);
    EXPECT_GT(fitted.rate(), lapse.rate());
  }
}

INSTANTIATE_TEST_SUITE_P(SeedsAndSpread, CoverageCase,
                         ::testing::Combine(::testing::Values(3, 4, 8),
                                            ::testing::Values(0.25 * kTolerance, 4 * kTolerance)),
                         [](const auto& info) {
                           return fmt::format(
                               "bisection_{}seeds_sigma{}", std::get<0>(info.param),
                               std::get<1>(info.param) < kTolerance ? "Small" : "Large");
                         });

// The design as it is used (plans/design_step.h): a pool of 400 packings, one trial each, run
// to its own N for a 2 % interval, against the fake worker with sigma = 3 % of F_s, within-seed
// noise w = sigma / 2 and arrest times t_a = 20 F / (theta - F) (so some arrests come after T
// and the estimand is F_s(T) = F_s T / (20 + T)). Its interval at the stop must cover F_s(T)
// within the binomial band of the nominal 95 % at this number of studies: 95 % +- 2.576
// standard errors (a correct interval falls outside it once in a hundred such tests; at 200
// studies 91.0-99.0 %). Per-seed bisection to the same target (tolerance 0.01, seeds added one
// at a time, on every second study) on the same synthetic packings must cost more worker-tau:
// what the design is for.
TEST(DesignCoverage, FromAPoolToItsTargetCoversFsOfTAndCostsLessThanBisection) {
  constexpr double kT = 1000, kWindow = 200, kPreparation = 50;
  const synthetic::Law law{1.0, 0.03, 20, 0.015};
  const double truth = law.Fs_at(kT);
  const int n = studies_per_case();
  DesignSettings s;
  s.low = kLow;
  s.high = kHigh;
  s.target = 0.02;
  s.max_seeds = 400;
  s.duration = kT;
  s.arrested_time = kWindow;
  s.preparation_tau = kPreparation;
  FitOptions fast;
  fast.sigma_interval = false;
  int covered = 0, statistical = 0;
  double design_tau = 0, paired_design_tau = 0, bisection_tau = 0;
  auto cost = [&](const std::vector<ThresholdTrial>& trials) {
    double tau = 0;
    std::set<std::int64_t> seeds;
    for (const ThresholdTrial& t : trials) tau += trial_cost(t, kWindow), seeds.insert(t.seed);
    return tau + kPreparation * static_cast<double>(seeds.size());
  };
  for (int k = 0; k < n; ++k) {
    const std::uint64_t study = 777000 + static_cast<std::uint64_t>(k);
    const std::vector<ThresholdTrial> done = run_design(law, study, s, 2);
    const ThresholdEstimate e = estimate_threshold(done, kT, fast);
    statistical += e.statistical;
    covered += e.statistical && e.Fs_low <= truth && truth <= e.Fs_high;
    design_tau += cost(done);
    // Bisection on every second study (its fits, with w profiled, cost ten times the design's;
    // the mean costs compared are 1.4-1.5x apart, far beyond the noise of 100 studies).
    if (k % 2 != 0) continue;
    paired_design_tau += cost(done);
    std::vector<ThresholdTrial> chains;
    for (int seed = 1; seed <= 400; ++seed) {
      bisection_chain(law, study, seed, {kLow, kHigh, 0.01, kT}, chains);
      if (seed < 3 || !step_model_near_target(chains, kT, 0.02)) continue;
      const ThresholdEstimate b = estimate_threshold(chains, kT, fast);
      if (b.statistical && 0.5 * (b.Fs_high - b.Fs_low) <= 0.02 * b.Fs) break;
    }
    bisection_tau += cost(chains);
  }
  const double rate = static_cast<double>(covered) / n, se = std::sqrt(0.95 * 0.05 / n);
  std::cout << fmt::format(
      "design from a pool to 2 %: {} studies, statistical {}, coverage {:.1f} % (band {:.1f}-{:.1f} "
      "%), worker-tau design {:.0f}; on the {} studies with bisection too: design {:.0f}, "
      "bisection {:.0f} (ratio {:.2f})\n",
      n, statistical, 100 * rate, 100 * (0.95 - 2.576 * se), 100 * (0.95 + 2.576 * se),
      design_tau / n, (n + 1) / 2, paired_design_tau / ((n + 1) / 2),
      bisection_tau / ((n + 1) / 2), bisection_tau / paired_design_tau);
  EXPECT_EQ(statistical, n);
  EXPECT_GE(rate, 0.95 - 2.576 * se);
  EXPECT_LE(rate, 0.95 + 2.576 * se);
  EXPECT_LT(paired_design_tau, bisection_tau);
}

// The (seed, force, verdict) of trials, sorted, for comparing two ways of getting them.
std::vector<std::tuple<std::int64_t, double, bool>> verdicts(
    const std::vector<ThresholdTrial>& ts) {
  std::vector<std::tuple<std::int64_t, double, bool>> out;
  for (const ThresholdTrial& t : ts) out.emplace_back(t.seed, t.F, t.arrested);
  std::sort(out.begin(), out.end());
  return out;
}

// The design on two workers as the driver runs it: a trial is planned whenever a worker is
// free, and trials finish in an order set by `finish_time` (seed, F -> when it ends after it
// starts). Returns the trials; `inversions` counts trials that finished before one of a lower
// seed still running.
template <class FinishTime>
std::vector<ThresholdTrial> run_design_async(const synthetic::Law& law, std::uint64_t study,
                                             const DesignSettings& s, FinishTime finish_time,
                                             int* inversions) {
  constexpr int kWorkers = 2;
  std::vector<ThresholdTrial> done, planned;
  std::vector<std::pair<double, PlannedTrial>> running;  // (when it ends, the trial)
  double now = 0;
  for (int events = 0; events < 2000; ++events) {
    std::vector<PlannedTrial> out;
    for (const auto& [when, p] : running) out.push_back(p);
    const DesignStep step =
        next_design_trials(done, out, s, kWorkers - static_cast<int>(running.size()));
    if (step.finished) break;
    for (const PlannedTrial& p : step.next) {
      running.emplace_back(now + finish_time(p.seed, p.F), p);
      planned.push_back(synthetic::run_trial(law, study, p.seed, p.F, s.duration));
    }
    if (running.empty()) break;
    const auto first = std::min_element(running.begin(), running.end(),
                                        [](const auto& a, const auto& b) { return a.first < b.first; });
    now = first->first;
    const PlannedTrial p = first->second;
    running.erase(first);
    for (const auto& [when, q] : running) *inversions += q.seed < p.seed;
    done.push_back(synthetic::run_trial(law, study, p.seed, p.F, s.duration));
  }
  return planned;
}

// The design's picks are a function of the results alone: on two workers, whether trials
// finish in the order they started, in a shuffled order, or in synchronous rounds, every study
// plans the same trials at the same forces and stops at the same N. (Before, each free worker
// was planned from whatever had finished: three real runs of one L = 18 design on the same
// packings took 27, 33 and 39 trials, studies/fs_estimate/NOTES.md.)
TEST(DesignDeterminism, TheSameTrialsWhateverOrderTheyFinishIn) {
  const synthetic::Law law{1.0, 0.03, 20, 0.015};
  DesignSettings s;
  s.low = kLow;
  s.high = kHigh;
  s.target = 0.02;
  s.max_seeds = 400;
  s.duration = 1000;
  s.arrested_time = 200;
  s.preparation_tau = 50;
  int in_order_inversions = 0, inversions = 0;
  for (std::uint64_t study = 900; study < 930; ++study) {
    const auto in_order = run_design_async(
        law, study, s, [](std::int64_t, double) { return 1.0; }, &in_order_inversions);
    const auto shuffled = run_design_async(law, study, s, [&](std::int64_t seed, double F) {
      // Durations from a hash of the trial: later seeds often finish first.
      return 1.0 + static_cast<double>(
                       synthetic::mix(study * 7919 + static_cast<std::uint64_t>(seed) +
                                      static_cast<std::uint64_t>(std::llround(F * 1e6))) %
                       1000) / 100.0;
    }, &inversions);
    const auto rounds = run_design(law, study, s, 2);
    ASSERT_GT(in_order.size(), 10u);
    EXPECT_EQ(verdicts(in_order), verdicts(shuffled)) << "study " << study;
    EXPECT_EQ(verdicts(in_order), verdicts(rounds)) << "study " << study;
  }
  EXPECT_EQ(in_order_inversions, 0);
  EXPECT_GT(inversions, 30);  // the shuffled runs did finish out of order, often
}

// The real driver, planners and store with the fake worker (fake_wetsim.cpp) in place of
// wetsim: on one worker each decision sees every earlier result, so the driver must plan exactly
// the trials that the planner's step functions plan in memory, and the reported estimate must be
// the estimator's on them; a relaunch plans nothing new (the same store, the same next trials).
class DriverWithFakeWorker : public ::testing::Test {
 protected:
  static constexpr double kFs = 0.01, kSigma = 0.001;
  static constexpr int kSalt = 5;
  std::string dir_ = wetsim::testing::fresh_test_dir(
      "fs_driver", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::string db_ = dir_ + "/store/wetsweep.sqlite";

  wetsim::testing::Outcome launch(const nlohmann::json& study) {
    const std::string path = dir_ + "/study.json";
    std::ofstream(path) << study.dump(2);
    return wetsim::testing::sh(fmt::format(
        "FAKE_FS={} FAKE_SIGMA={} FAKE_SALT={} {} --db {} --jobs 1 --wetsim {} launch {}", kFs,
        kSigma, kSalt, WETSWEEP_EXE, db_, FAKE_WETSIM_EXE, path));
  }
  std::vector<ThresholdTrial> stored_trials(const std::string& name) {
    const auto store = wetstore::Store::open(db_);
    const auto by_point = trials_by_point(*store, *store->study_id(name));
    EXPECT_EQ(by_point.size(), 1u);
    return by_point.empty() ? std::vector<ThresholdTrial>{} : by_point.begin()->second.done;
  }
  // The design settings of the fake studies below (their "bisection" and "design" objects).
  static DesignSettings fake_design(int pool) {
    DesignSettings s;
    s.low = 0.006;
    s.high = 0.016;
    s.duration = 200;
    s.arrested_time = 50;
    s.target = 0.02;
    s.max_seeds = pool;
    return s;
  }
  static nlohmann::json base() {
    return {{"model", {{"L", 12}, {"phi", 0.7}}}, {"preparation", {{"inflation_time", 5}}}};
  }
};

TEST_F(DriverWithFakeWorker, DesignStudyPlansWhatTheDesignStepPlans) {
  const nlohmann::json study = {
      {"name", "fake_design"},
      {"measurement", "F_s_design"},
      {"base", base()},
      {"axes", {{"preparation.seed", {{"from", 1}, {"to", 30}}}}},
      {"bisection", {{"low", 0.006}, {"high", 0.016}, {"duration", 200}, {"arrested_time", 50}}},
      {"design", {{"target", 0.02}, {"budget_tau", 3000}, {"min_seeds", 3}}}};
  wetsim::testing::Outcome o = launch(study);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("budget of 3000 worker-tau spent"), std::string::npos) << o.output;
  DesignSettings s = fake_design(30);
  s.budget_tau = 3000;
  const auto expected = run_design({kFs, kSigma, 0}, kSalt, s, 1);
  const auto stored = stored_trials("fake_design");
  ASSERT_GE(stored.size(), 10u);
  EXPECT_EQ(verdicts(stored), verdicts(expected));
  const ThresholdEstimate a = estimate_threshold(stored, 200),
                          b = estimate_threshold(expected, 200);
  EXPECT_EQ(a.Fs, b.Fs);
  EXPECT_EQ(a.Fs_high - a.Fs_low, b.Fs_high - b.Fs_low);
  o = launch(study);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("0 runs to do"), std::string::npos) << o.output;
  EXPECT_EQ(stored_trials("fake_design").size(), stored.size());
}

// A dry run's prediction held against the launch it predicts (issue: dry runs that hold), on
// the fake worker as a machine of known speed (FAKE_SPEED: its bench reports the speed, and each
// trial the wall seconds its particle-steps take at it), so the verdict reads no clock: the
// dry run must time this machine at that speed, the bisection must run exactly the trials it
// announces (both ends and a cut per chain, then log2(range / tolerance) - 1 rounds of one),
// the design no more than its pool, and the launch's worker time must stay within the time
// the dry run gives for two workers (the particle-steps it prints, rounded to three digits).
TEST_F(DriverWithFakeWorker, TheDryRunsTrialsAndWorkerTimeHoldForTheLaunch) {
  constexpr double kSpeed = 2e7;
  const auto wetsweep = [&](const std::string& db, const std::string& path,
                            const std::string& args) {
    return wetsim::testing::sh(fmt::format(
        "FAKE_SPEED={} FAKE_FS={} FAKE_SIGMA={} FAKE_SALT={} {} --db {} --jobs 2 --wetsim {} "
        "launch {} {}",
        kSpeed, kFs, kSigma, kSalt, WETSWEEP_EXE, db, FAKE_WETSIM_EXE, path, args));
  };
  const nlohmann::json bisection = {
      {"name", "fake_bisection"},
      {"measurement", "F_s_bisection"},
      {"base", base()},
      {"axes", {{"preparation.seed", {1, 2, 3, 4}}}},
      {"bisection",
       {{"low", 0.006}, {"high", 0.016}, {"tolerance", 0.001}, {"duration", 200},
        {"arrested_time", 50}}}};
  nlohmann::json design = bisection;
  design["name"] = "fake_design_timed";
  design["measurement"] = "F_s_design";
  design["axes"] = {{"preparation.seed", {{"from", 1}, {"to", 12}}}};
  design["bisection"].erase("tolerance");
  design["design"] = {{"target", 0.02}, {"min_seeds", 3}};
  for (const nlohmann::json& study : {bisection, design}) {
    const std::string name = study["name"], path = dir_ + "/" + name + ".json",
                      db = dir_ + "/" + name + ".sqlite";  // a store each: no run shared
    std::ofstream(path) << study.dump(2);
    const wetsim::testing::Outcome dry = wetsweep(db, path, "--dry-run");
    ASSERT_EQ(dry.rc, 0) << dry.output;
    EXPECT_NE(dry.output.find("per worker 2e+07 particle-steps/s from 2 wetsim benches run at "
                              "once now"),
              std::string::npos)
        << dry.output;
    std::smatch m;
    const bool is_design = study["measurement"] == "F_s_design";
    const std::regex said(is_design ? R"(at most (\d+) trials, ([0-9.e+]+) particle-steps)"
                                    : R"(about (\d+) trials, at most ([0-9.e+]+) particle-steps)");
    ASSERT_TRUE(std::regex_search(dry.output, m, said)) << dry.output;
    const int trials = std::stoi(m[1]);
    const double particle_steps = std::stod(m[2]);
    EXPECT_EQ(trials, is_design ? 12 : 4 * 3 + 4 * 3) << dry.output;

    const wetsim::testing::Outcome run = wetsweep(db, path, "");
    ASSERT_EQ(run.rc, 0) << run.output;
    const auto store = wetstore::Store::open(db);
    const std::int64_t id = *store->study_id(name);
    const int ran = store->counts(id).at(wetstore::RunState::kDone);
    if (is_design) {
      EXPECT_LE(ran, trials);
      EXPECT_GE(ran, 3);
    } else {
      EXPECT_EQ(ran, trials) << run.output;
    }
    const double worker_seconds = store->totals(id).wall_seconds;
    EXPECT_GT(worker_seconds, 0);
    EXPECT_LE(worker_seconds, particle_steps * 1.005 / kSpeed) << dry.output;
  }
}

// The design as the driver runs it, measured: 50 studies (the fake worker with F_s = 0.01,
// sigma 1 % of it, a salt per study) each launched, stopped by SIGTERM from its 8th trial (an
// event, FAKE_STOP_AFTER), and resumed. On one worker every decision sees every earlier result,
// so each study's trials must be exactly those the design step plans in memory, interruption
// or not; and over the 50 studies the reported 95 % interval must cover F_s within the binomial
// band of the nominal 95 % at 50 studies (95 % +- 2.576 standard errors: 87.1-100 %).
TEST_F(DriverWithFakeWorker, DesignCoverageThroughLaunchInterruptAndResume) {
  constexpr int kStudies = 50;
  constexpr double kSigma1 = 0.0001;
  int covered = 0;
  for (int k = 0; k < kStudies; ++k) {
    const std::string name = fmt::format("fake_cov_{}", k);
    // A store per study: runs are shared by content, and the fake's salt is not in the spec.
    db_ = fmt::format("{}/store_{}/wetsweep.sqlite", dir_, k);
    const nlohmann::json study = {
        {"name", name},
        {"measurement", "F_s_design"},
        {"base", base()},
        {"axes", {{"preparation.seed", {{"from", 1}, {"to", 400}}}}},
        {"bisection",
         {{"low", 0.006}, {"high", 0.016}, {"duration", 200}, {"arrested_time", 50}}},
        {"design", {{"target", 0.02}}}};
    const std::string path = dir_ + "/" + name + ".json";
    std::ofstream(path) << study.dump(2);
    const std::string env = fmt::format("FAKE_FS={} FAKE_SIGMA={} FAKE_SALT={}", kFs, kSigma1,
                                        1000 + k);
    const std::string counter = dir_ + "/" + name + ".count";
    const auto first = wetsim::testing::sh(fmt::format(
        "FAKE_STOP_AFTER=8 FAKE_COUNTER={} {} {} --db {} --jobs 1 --wetsim {} launch {}", counter,
        env, WETSWEEP_EXE, db_, FAKE_WETSIM_EXE, path));
    ASSERT_NE(first.rc, 0) << "the driver was not stopped midway: " << first.output;
    const auto resumed = wetsim::testing::sh(fmt::format("{} {} --db {} --jobs 1 --wetsim {} resume {}",
                                                         env, WETSWEEP_EXE, db_, FAKE_WETSIM_EXE,
                                                         name));
    ASSERT_EQ(resumed.rc, 0) << resumed.output;
    const DesignSettings s = fake_design(400);
    const auto stored = stored_trials(name);
    ASSERT_EQ(verdicts(stored), verdicts(run_design({kFs, kSigma1, 0}, 1000 + k, s, 1)))
        << name << "\n" << first.output << resumed.output;
    const auto results = wetsim::testing::sh(fmt::format(
        "{} --db {} --wetsim {} results {} --json", WETSWEEP_EXE, db_, FAKE_WETSIM_EXE, name));
    ASSERT_EQ(results.rc, 0) << results.output;
    const nlohmann::json model =
        nlohmann::json::parse(results.output)["points"][0]["threshold_model"];
    ASSERT_TRUE(model["statistical"].get<bool>()) << model.dump();
    covered += model["F_s_low"].get<double>() <= kFs && kFs <= model["F_s_high"].get<double>();
  }
  const double rate = static_cast<double>(covered) / kStudies;
  const double se = std::sqrt(0.95 * 0.05 / kStudies);
  std::cout << fmt::format("design through the driver: {}/{} covered ({:.1f} %)\n", covered,
                           kStudies, 100 * rate);
  EXPECT_GE(rate, 0.95 - 2.576 * se);
}

TEST_F(DriverWithFakeWorker, BisectionStudyPlansWhatTheBisectionRulePlans) {
  const nlohmann::json study = {{"name", "fake_bisection"},
                                {"measurement", "F_s_bisection"},
                                {"base", base()},
                                {"axes", {{"preparation.seed", {1, 2, 3}}}},
                                {"bisection",
                                 {{"low", 0.006},
                                  {"high", 0.016},
                                  {"tolerance", 0.0005},
                                  {"duration", 200},
                                  {"arrested_time", 50},
                                  {"trials_per_round", 1}}}};
  const wetsim::testing::Outcome o = launch(study);
  ASSERT_EQ(o.rc, 0) << o.output;
  const auto expected = bisection_study({kFs, kSigma, 0}, kSalt, 3, {0.006, 0.016, 0.0005, 200});
  EXPECT_EQ(verdicts(stored_trials("fake_bisection")), verdicts(expected));

  // results --trials, then estimate on that file, gives results' own threshold model; the
  // same file twice pools to the same (one packing at one force is one verdict).
  const std::string csv = dir_ + "/trials.csv";
  const auto exported = wetsim::testing::sh(
      fmt::format("{} --db {} --wetsim {} results fake_bisection --trials > {}", WETSWEEP_EXE,
                  db_, FAKE_WETSIM_EXE, csv));
  ASSERT_EQ(exported.rc, 0) << exported.output;
  const auto results = wetsim::testing::sh(
      fmt::format("{} --db {} --wetsim {} results fake_bisection --json", WETSWEEP_EXE, db_,
                  FAKE_WETSIM_EXE));
  ASSERT_EQ(results.rc, 0) << results.output;
  const nlohmann::json model =
      nlohmann::json::parse(results.output)["points"][0]["threshold_model"];
  for (const std::string& files : {csv, csv + " " + csv}) {
    const auto estimated =
        wetsim::testing::sh(fmt::format("{} estimate {} --json", WETSWEEP_EXE, files));
    ASSERT_EQ(estimated.rc, 0) << estimated.output;
    const nlohmann::json e = nlohmann::json::parse(estimated.output).begin().value();
    for (const char* key : {"F_s", "F_s_low", "F_s_high", "sigma", "seeds", "trials", "by_T",
                            "seed_brackets", "survival"}) {
      EXPECT_EQ(e[key], model[key]) << key;
    }
  }
}

// A trials file that is not one is refused with exit 2, naming the file, the line and the
// field; nothing is estimated from the rest.
TEST_F(DriverWithFakeWorker, MalformedTrialsFilesExit2NamingLineAndField) {
  const std::string header = "point,seed,F_e,length,arrested,arrest_time\n";
  const std::string good = "\"{}\",1,0.01,1000,1,120\n";
  for (const auto& [body, expected] : std::vector<std::pair<std::string, std::string>>{
           {"seed,F\n", ":1: not a trials file"},
           {header + good + "\"{}\",1,0.01,1000,2,\n", ":3: arrested: must be 0 or 1"},
           {header + "\"{}\",x,0.01,1000,1,10\n", ":2: seed: not a finite number"},
           {header + "\"{}\",1,nan,1000,1,10\n", ":2: F_e: not a finite number"},
           {header + "\"{}\",1,0.01,1000,1,2000\n", ":2: arrest_time: must lie in [0, length"},
           {header + "\"{}\",1,0.01,1000,0,5\n", ":2: arrest_time: must be empty"},
           {header + "\"{}\",1,0.01,-5,0,\n", ":2: length: must be > 0"},
           {header + "\"{},1,0.01,1000,0,\n", ":2: a quote is not closed"},
           {header + "\"{}\",1,0.01\n", ":2: 3 fields, expected 6"},
           {header, "no trials in"}}) {
    const std::string file = dir_ + "/bad.csv";
    std::ofstream(file) << body;
    const auto o = wetsim::testing::sh(fmt::format("{} estimate {}", WETSWEEP_EXE, file));
    EXPECT_EQ(o.rc, 2) << body << o.output;
    EXPECT_NE(o.output.find(expected), std::string::npos) << body << o.output;
  }
  const auto folder = wetsim::testing::sh(fmt::format("{} estimate {}", WETSWEEP_EXE, dir_));
  EXPECT_EQ(folder.rc, 2);
  EXPECT_NE(folder.output.find("cannot read the trials file: is a directory"), std::string::npos)
      << folder.output;
  // A full disk under the output is an I/O error, not a silent success (the subshell keeps
  // stderr on the pipe while stdout goes to /dev/full).
  const std::string good_file = dir_ + "/good.csv";
  std::ofstream(good_file) << header << good;
  const auto full =
      wetsim::testing::sh(fmt::format("({} estimate {} > /dev/full)", WETSWEEP_EXE, good_file));
  EXPECT_EQ(full.rc, 4) << full.output;
  EXPECT_NE(full.output.find("cannot write the output: No space left on device"), std::string::npos)
      << full.output;
  const auto missing =
      wetsim::testing::sh(fmt::format("{} estimate {}/none.csv", WETSWEEP_EXE, dir_));
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.output.find("none.csv: cannot read the trials file: No such file"),
            std::string::npos)
      << missing.output;
}

}  // namespace
}  // namespace wetsweep
