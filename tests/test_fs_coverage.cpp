// Do the F_s intervals mean what they say? The fake worker of synthetic_thresholds.h (a known
// F_s and sigma, no simulation) answers the trials that the real planners ask for: per-seed
// bisection (bisection_plan.h's first_trials and next_trials) and the sequential design
// (design_step.h); the real estimator (threshold_fit.h) then gives F_s's 95 % interval, and
// over many synthetic studies that interval must cover the true F_s in 93-97 % of them.
// WETSWEEP_COVERAGE_STUDIES sets the studies per case (default 200, seconds per case);
// studies/fs_estimate/coverage.sh runs 2000 per case and prints the table.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "estimate/threshold_fit.h"
#include "plans/bisection_plan.h"
#include "plans/design_step.h"
#include "synthetic_thresholds.h"

namespace wetsweep {
namespace {

constexpr double kLow = 0.6, kHigh = 1.6, kTolerance = 0.05, kDuration = 1000;

int studies_per_case() {
  const char* v = std::getenv("WETSWEEP_COVERAGE_STUDIES");
  return v ? std::max(1, std::atoi(v)) : 200;
}

std::vector<ThresholdTrial> bisection_study(const synthetic::Law& law, std::uint64_t study,
                                            int seeds) {
  std::vector<ThresholdTrial> all;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::vector<double> arrested, fluid;
    std::vector<double> next = first_trials(kLow, kHigh, kTolerance, 1);
    for (int round = 0; round < 12 && !next.empty(); ++round) {
      for (double F : next) {
        const ThresholdTrial t = synthetic::run_trial(law, study, seed, F, kDuration);
        all.push_back(t);
        (t.arrested ? arrested : fluid).push_back(F);
      }
      const BisectionStep s = next_trials(arrested, fluid, kTolerance, 1);
      if (s.closed) break;
      next = s.next;
    }
  }
  return all;
}

std::vector<ThresholdTrial> design_study(const synthetic::Law& law, std::uint64_t study, int seeds,
                                         double target, double budget_tau) {
  DesignSettings s;
  s.low = kLow;
  s.high = kHigh;
  s.target = target;
  s.budget_tau = budget_tau;
  s.min_seeds = std::min(3, seeds);
  s.max_seeds = seeds;
  s.duration = kDuration;
  std::vector<ThresholdTrial> done;
  for (int round = 0; round < 400; ++round) {
    const DesignStep step = next_design_trials(done, {}, s, 2);
    if (step.finished || step.next.empty()) break;
    for (const PlannedTrial& p : step.next) {
      done.push_back(synthetic::run_trial(law, study, p.seed, p.F, kDuration));
    }
  }
  return done;
}

struct Coverage {
  int studies = 0, covered = 0, no_estimate = 0;
  double trials = 0, width = 0;
  double rate() const { return static_cast<double>(covered) / studies; }
};

Coverage measure(bool design, int seeds, double sigma, std::uint64_t salt) {
  const synthetic::Law law{1.0, sigma, 0};
  Coverage c;
  FitOptions fast;
  fast.sigma_interval = false;
  const int n = studies_per_case();
  for (int k = 0; k < n; ++k) {
    const std::uint64_t study = salt * 1000003ULL + k;
    const auto trials = design ? design_study(law, study, seeds, 0.0, 10 * seeds * kDuration)
                               : bisection_study(law, study, seeds);
    const ThresholdEstimate e = estimate_threshold(trials, kDuration, fast);
    ++c.studies;
    c.trials += trials.size();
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
      "coverage {:9} seeds {} sigma/tol {:5.2f}: {:4d}/{:4d} = {:5.1f} % (no estimate {}), mean "
      "trials {:5.1f}, mean width {:.4f} F_s\n",
      design ? "design" : "bisection", seeds, sigma / kTolerance, c.covered, c.studies,
      100 * c.rate(), c.no_estimate, c.trials, c.width);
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

class CoverageCase : public ::testing::TestWithParam<std::tuple<bool, int, double>> {};

TEST_P(CoverageCase, IntervalCoversTheTrueFsAtTheNominalRate) {
  const auto [design, seeds, sigma] = GetParam();
  const Coverage c =
      measure(design, seeds, sigma,
              17 + seeds + (design ? 100 : 0) + static_cast<std::uint64_t>(1000 * sigma));
  if (!design && sigma < kTolerance) {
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
  for (bool design : {false, true}) {
    const Coverage c = measure(design, 2, 4 * kTolerance, 2);
    EXPECT_GE(c.rate(), 0.93);
    EXPECT_EQ(c.no_estimate, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(SeedsAndSpread, CoverageCase,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(3, 4, 8),
                                            ::testing::Values(0.25 * kTolerance, 4 * kTolerance)),
                         [](const auto& info) {
                           return fmt::format(
                               "{}_{}seeds_sigma{}",
                               std::get<0>(info.param) ? "design" : "bisection",
                               std::get<1>(info.param),
                               std::get<2>(info.param) < kTolerance ? "Small" : "Large");
                         });

}  // namespace
}  // namespace wetsweep
