// The threshold estimate of F_s (sweep/estimate): exact values on small cases, the rules that
// make its interval honest (never narrower than a shared bracket, narrowing with seeds and not
// with trials of one seed, a degenerate fit said and replaced by the brackets), F_s against
// trial length, and Kaplan-Meier against a hand computation.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "estimate/bracketed_t.h"
#include "estimate/seed_bootstrap.h"
#include "estimate/survival.h"
#include "estimate/threshold_fit.h"
#include "synthetic_thresholds.h"
#include "estimate/threshold_likelihood.h"
#include "report/threshold_report.h"

namespace wetsweep {
namespace {

using nlohmann::json;

ThresholdTrial arrested(std::int64_t seed, double F, double at, double length = 1000) {
  return {seed, F, length, true, at};
}
ThresholdTrial fluid(std::int64_t seed, double F, double length = 1000) {
  return {seed, F, length, false, -1};
}

// Seed s's trials bisecting [lo, hi] around a known threshold down to `width`.
void bisect(std::vector<ThresholdTrial>& out, std::int64_t seed, double theta, double lo, double hi,
            double width) {
  out.push_back(arrested(seed, lo, 100));
  out.push_back(fluid(seed, hi));
  while (hi - lo > width) {
    const double mid = 0.5 * (lo + hi);
    if (mid < theta) {
      out.push_back(arrested(seed, mid, 100));
      lo = mid;
    } else {
      out.push_back(fluid(seed, mid));
      hi = mid;
    }
  }
}

TEST(ThresholdEstimate, CutoffIsTheStudentTIntervalOfExactThresholds) {
  EXPECT_NEAR(likelihood_cutoff(3), 3 * std::log1p(4.302653 * 4.302653 / 2), 1e-9);
  EXPECT_NEAR(likelihood_cutoff(3), 6.984, 1e-3);
  EXPECT_NEAR(likelihood_cutoff(8), 4.697, 1e-3);
  EXPECT_NEAR(likelihood_cutoff(100000), 3.841, 1e-3);
  EXPECT_TRUE(std::isinf(likelihood_cutoff(1)));
  EXPECT_NEAR(student_t975(40), 2.021075, 5e-5);  // beyond the table: Cornish-Fisher
}

TEST(ThresholdEstimate, OneSeedFallsBackToItsBracketAndSaysSo) {
  std::vector<ThresholdTrial> t = {arrested(1, 0.008, 200), fluid(1, 0.010), fluid(1, 0.012)};
  const ThresholdEstimate e = estimate_threshold(t, 1000);
  EXPECT_EQ(e.method, "brackets");
  // The bracket is that seed's, named, and no interval for the population.
  EXPECT_NE(e.note.find("one seed (seed 1): its bracket is that packing's threshold, not an "
                        "interval for the population's F_s"),
            std::string::npos)
      << e.note;
  EXPECT_FALSE(e.statistical);
  EXPECT_TRUE(e.has_estimate);
  EXPECT_DOUBLE_EQ(e.Fs_low, 0.008);
  EXPECT_DOUBLE_EQ(e.Fs_high, 0.010);
  EXPECT_DOUBLE_EQ(e.Fs, 0.009);
}

TEST(ThresholdEstimate, CompleteSeparationOneSidedHasNoEstimate) {
  std::vector<ThresholdTrial> t = {arrested(1, 0.008, 200), arrested(2, 0.010, 300)};
  const ThresholdEstimate e = estimate_threshold(t, 1000);
  EXPECT_FALSE(e.has_estimate);
  EXPECT_NE(e.note.find("every trial arrested: F_s > 0.01"), std::string::npos);
}

// Four seeds on one bracket [a, b]: the model cannot be fitted (complete separation), and the
// interval is Student's t over the four, widened to every placement of each seed's threshold in
// [a, b]. Its upper end is at a corner with k seeds at b and 4 - k at a: mean a + k d / 4 and
// sample variance k (4 - k) d^2 / 12 (d = b - a); the largest over k is k = 3, where the mean
// gains more than the spread loses (a + 1.545 d, against a + 1.419 d with two at each end).
TEST(ThresholdEstimate, SeedsSharingOneBracketGiveTheTIntervalTheBracketAllows) {
  std::vector<ThresholdTrial> t;
  const double a = 0.00169, b = 0.00182;
  for (int s = 1; s <= 4; ++s) {
    t.push_back(arrested(s, a, 300));
    t.push_back(fluid(s, b));
  }
  const ThresholdEstimate e = estimate_threshold(t, 1000);
  EXPECT_EQ(e.method, kBracketedTMethod);
  EXPECT_TRUE(e.statistical);
  EXPECT_NE(e.note.find("complete separation"), std::string::npos) << e.note;
  const double d = b - a, c = student_t975(3) / 2;
  double upper = 0;
  for (int k = 0; k <= 4; ++k) upper = std::max(upper, a + k * d / 4 + c * d * std::sqrt(k * (4 - k) / 12.0));
  EXPECT_NEAR(upper, a + (0.75 + c * 0.5) * d, 1e-15);  // k = 3
  EXPECT_NEAR(e.Fs, 0.5 * (a + b), 1e-15);
  EXPECT_NEAR(e.Fs_high, upper, 1e-15);
  EXPECT_NEAR(e.Fs_low, a + b - upper, 1e-15);  // the mirror image
  EXPECT_LT(e.Fs_low, a);  // never narrower than the bracket every seed shares
  EXPECT_GT(e.Fs_high, b);
}

// What two seeds on one ramp step allow (the demo's phi 0.70: both seeds in [0.0085, 0.009]):
// one at each end, t with one degree of freedom, 12.7 / sqrt(2) times their standard deviation
// (0.0005 / sqrt(2)): +-0.0032 about 0.00875, not the step's +-0.00025. With one seed the hull
// stays, and says it is no interval; with a seed bracketed on one side only the interval would be
// open on that side, so there is none, and the note says why.
TEST(ThresholdEstimate, TwoSeedsOnOneStepCountAsTwoSeeds) {
  const std::vector<ThresholdTrial> two = {arrested(1, 0.0085, 0), fluid(1, 0.009),
                                           arrested(2, 0.0085, 0), fluid(2, 0.009)};
  const ThresholdEstimate e = estimate_threshold(two, 1000);
  ASSERT_TRUE(e.statistical) << e.note;
  const double half = student_t975(1) / std::sqrt(2.0) * 0.0005 / std::sqrt(2.0);
  EXPECT_NEAR(e.Fs_low, 0.00875 - half, 1e-15);
  EXPECT_NEAR(e.Fs_high, 0.00875 + half, 1e-15);
  EXPECT_NEAR(e.Fs_high - e.Fs_low, 2 * 0.0031766, 1e-6);
  const json j = estimate_json(e);
  EXPECT_EQ(j["method"], "bracketed t");
  EXPECT_EQ(j["interval"].get<std::string>().rfind("95 % or more: Student's t over the seeds", 0),
            0u)
      << j["interval"];
  std::vector<ThresholdTrial> open = two;
  open.push_back(fluid(3, 0.0095));  // seed 3: only a fluid verdict, its threshold below 0.0095
  const ThresholdEstimate o = estimate_threshold(open, 1000);
  EXPECT_FALSE(o.statistical);
  EXPECT_EQ(o.method, "brackets");
  EXPECT_NE(o.note.find("1 seed(s) bracketed on one side only leave it open"), std::string::npos)
      << o.note;
}

// Beyond 16 seeds the ends are outer bounds (the mean's extreme plus the largest spread about
// the hull's centre); they hold every corner's t interval, checked here on random corners.
TEST(ThresholdEstimate, BracketedTBeyondSixteenSeedsHoldsEveryCorner) {
  std::vector<SeedBracket> brackets;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int s = 0; s < 20; ++s) {
    SeedBracket b;
    b.seed = s;
    b.low = 1 + 0.1 * u(rng);
    b.high = b.low + 0.02 + 0.05 * u(rng);
    brackets.push_back(b);
  }
  const BracketedT t = bracketed_t_interval(brackets);
  ASSERT_TRUE(t.defined);
  EXPECT_FALSE(t.exact);
  const double c = student_t975(19) / std::sqrt(20.0);
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<double> x;
    double sum = 0;
    for (const SeedBracket& b : brackets) {
      x.push_back(u(rng) < 0.5 ? b.low : b.high);
      sum += x.back();
    }
    const double mean = sum / 20;
    double ss = 0;
    for (double v : x) ss += (v - mean) * (v - mean);
    const double half = c * std::sqrt(ss / 19);
    ASSERT_LE(t.low, mean - half);
    ASSERT_GE(t.high, mean + half);
  }
  // Up to 16 seeds the ends are found over every corner, not bounded.
  brackets.resize(16);
  const BracketedT e = bracketed_t_interval(brackets);
  EXPECT_TRUE(e.exact);
}

// One trial per seed, every arrested force below every fluid one (what an adaptive staircase
// gives early on): the likelihood would give the gap between them as the interval, however
// few the seeds; it is refused, and with no seed bracketed there is no estimate.
TEST(ThresholdEstimate, SeparatedSingleTrialsGiveNoNarrowInterval) {
  std::vector<ThresholdTrial> t = {arrested(1, 0.0075, 100), arrested(2, 0.0095, 300),
                                   fluid(3, 0.00955),        fluid(4, 0.0096),
                                   fluid(5, 0.0097),         fluid(6, 0.0100)};
  const ThresholdEstimate e = estimate_threshold(t, 1000);
  EXPECT_EQ(e.method, "brackets");
  EXPECT_FALSE(e.has_estimate);
  EXPECT_NE(e.note.find("complete separation"), std::string::npos) << e.note;
}

// Quasi-complete separation: eight single-trial seeds separated but for one arrested and one
// fluid verdict at the same force. sigma -> 0 with the threshold at that force explains them,
// and the fit's interval shrank to +-0.9 % around it (F_s = 1 [0.991, 1.009], sigma 5e-6, in
// the issue that found it); it is caught like complete separation and says so.
TEST(ThresholdEstimate, QuasiCompleteSeparationIsCaughtAndGivesNoNarrowInterval) {
  std::vector<ThresholdTrial> t = {arrested(1, 0.90, 100), arrested(2, 0.95, 200),
                                   arrested(3, 0.98, 300), arrested(4, 1.00, 300),
                                   fluid(5, 1.00),         fluid(6, 1.02),
                                   fluid(7, 1.05),         fluid(8, 1.10)};
  const ThresholdEstimate e = estimate_threshold(t, 1000);
  EXPECT_EQ(e.method, "brackets") << e.Fs << " [" << e.Fs_low << ", " << e.Fs_high << "]";
  EXPECT_FALSE(e.statistical);
  EXPECT_NE(e.note.find("quasi-complete separation (arrested and fluid verdicts meet only at F = 1)"),
            std::string::npos)
      << e.note;
  // Overlap beyond the tie (a fluid verdict below an arrested one) identifies the fit, but nine
  // single trials with one overlap say too little of the spread for an interval: one trial per
  // packing is worth a fraction of an exact threshold (single_trial_seeds).
  t.push_back(fluid(9, 0.97));
  const ThresholdEstimate f = estimate_threshold(t, 1000);
  EXPECT_FALSE(f.statistical);
  EXPECT_NE(f.note.find("single trials say too little of the spread"), std::string::npos)
      << f.note;
  // Forty packings more, one trial each around F = 1 (spread 3 %): the reference posterior's
  // interval, named as such wherever the point is read.
  const synthetic::Law law{1.0, 0.03, 0, 0};
  for (int seed = 10; seed < 50; ++seed) {
    t.push_back(synthetic::run_trial(law, 3, seed, 0.96 + 0.002 * (seed - 10), 1000));
  }
  const ThresholdEstimate g = estimate_threshold(t, 1000);
  EXPECT_TRUE(g.statistical) << g.note;
  EXPECT_EQ(g.method, "reference posterior");
  EXPECT_LT(g.Fs_low, g.Fs);
  EXPECT_GT(g.Fs_high, g.Fs);
  const json point = threshold_point_json(t);
  const std::string interval = point["interval"].get<std::string>();
  EXPECT_EQ(interval.rfind("95 %: the reference posterior", 0), 0u) << interval;
  EXPECT_NE(interval.find("at 96 %"), std::string::npos) << interval;  // the calibrated level
}

// What results, the report, the figures and pandas read: the point's JSON says whether its
// interval is a 95 % one; a fallback's is not, and nothing there calls it one.
TEST(ThresholdEstimate, APointsJsonSaysWhetherItsIntervalIsStatistical) {
  const json one = threshold_point_json({arrested(1, 0.008, 200), fluid(1, 0.010)});
  EXPECT_EQ(one["statistical"], false);
  EXPECT_EQ(one["interval"].get<std::string>().find("95 %"), std::string::npos) << one["interval"];
  EXPECT_NE(one["interval"].get<std::string>().find("not a statistical interval"), std::string::npos);
  std::vector<ThresholdTrial> t;
  for (int s = 1; s <= 6; ++s) bisect(t, s, 0.009 + 0.0004 * s, 0.004, 0.016, 2e-4);
  const json fit = threshold_point_json(t);
  EXPECT_EQ(fit["statistical"], true);
  EXPECT_EQ(fit["interval"].get<std::string>().rfind("95 % profile likelihood", 0), 0u);
  for (const json& e : fit["by_T"]) EXPECT_TRUE(e.contains("statistical"));
}

// The text table: points in the numeric order of their axes (0.65, 0.7, 0.75, not as text),
// named by their axes ("phi 0.7"), and sigma with its interval, "<= hi" where the data cannot
// exclude no spread, "unresolved" where they bound it from neither side.
TEST(ThresholdEstimate, TheTableOrdersPointsByValueNamesThemAndSaysWhatSigmaIs) {
  std::vector<ThresholdTrial> t;
  for (int s = 1; s <= 6; ++s) bisect(t, s, 0.009 + 0.0004 * s, 0.004, 0.016, 2e-4);
  json fit = threshold_point_json(t);
  fit["sigma_interval"] = true;
  std::map<std::string, json> points;
  json bounded = fit, below = fit, open = fit;
  bounded["sigma"] = 0.0012, bounded["sigma_low"] = 0.0007, bounded["sigma_high"] = 0.0025;
  below["sigma"] = 4e-7, below["sigma_low"] = 0.0, below["sigma_high"] = 0.00023;
  open["sigma"] = 4e-7, open["sigma_low"] = 0.0, open["sigma_high"] = nullptr;
  points[R"({"model.phi":0.75})"] = below;
  points[R"({"model.phi":0.7})"] = bounded;
  points[R"({"model.phi":0.65})"] = open;
  std::ostringstream out;
  print_threshold_table(points, out);
  const std::string s = out.str();
  const std::size_t a = s.find("  phi 0.65 "), b = s.find("  phi 0.7 "), c = s.find("  phi 0.75 ");
  ASSERT_NE(a, std::string::npos) << s;
  ASSERT_NE(b, std::string::npos) << s;
  ASSERT_NE(c, std::string::npos) << s;
  EXPECT_LT(a, b) << s;
  EXPECT_LT(b, c) << s;
  EXPECT_EQ(s.find("model.phi"), std::string::npos) << s;
  EXPECT_NE(s.find("0.0012 [0.0007, 0.0025]"), std::string::npos) << s;
  EXPECT_NE(s.find("<= 0.00023"), std::string::npos) << s;
  EXPECT_NE(s.find("unresolved"), std::string::npos) << s;
  EXPECT_EQ(s.find("4e-07"), std::string::npos) << s;  // no boundary value printed as a sigma
}

// Two seeds far apart: the t interval with one degree of freedom reaches below F = 0, which
// no force amplitude can be; the interval stops at 0 and says so.
TEST(ThresholdEstimate, AnIntervalNeverReachesBelowZeroForce) {
  std::vector<ThresholdTrial> t;
  bisect(t, 1, 0.004, 0.001, 0.02, 1e-4);
  bisect(t, 2, 0.012, 0.001, 0.02, 1e-4);
  const ThresholdEstimate e = estimate_threshold(t, 1000);
  ASSERT_EQ(e.method, "profile likelihood");
  EXPECT_EQ(e.Fs_low, 0.0);
  EXPECT_GT(e.Fs_high, 0.012);
  EXPECT_GT(e.Fs, 0.006);
  EXPECT_LT(e.Fs, 0.010);
  EXPECT_NE(e.note.find("cut at F = 0"), std::string::npos) << e.note;
}

TEST(ThresholdEstimate, IntervalNarrowsWithSeedsNotWithTrialsOfOneSeed) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> theta(0.009, 0.0005);
  std::vector<double> thetas;
  for (int s = 0; s < 16; ++s) thetas.push_back(theta(rng));
  auto width = [&](int seeds, double tol, int extra_seed_depth) {
    std::vector<ThresholdTrial> t;
    for (int s = 0; s < seeds; ++s) {
      bisect(t, s + 1, thetas[s], 0.006, 0.012,
             s == 0 ? tol / std::ldexp(1.0, extra_seed_depth) : tol);
    }
    const ThresholdEstimate e = estimate_threshold(t, 1000);
    EXPECT_EQ(e.method, "profile likelihood");
    EXPECT_GT(e.Fs, e.Fs_low);
    EXPECT_LT(e.Fs, e.Fs_high);
    return e.Fs_high - e.Fs_low;
  };
  const double w4 = width(4, 1e-4, 0), w16 = width(16, 1e-4, 0);
  EXPECT_LT(w16, 0.5 * w4);                  // four times the seeds: about half (t and sqrt(n))
  const double w4_deep = width(4, 1e-4, 8);  // one seed pinned 256 times finer
  EXPECT_GT(w4_deep, 0.8 * w4);
}

TEST(ThresholdEstimate, NonMonotoneSeedIsDataNotAnError) {
  std::vector<ThresholdTrial> t;
  bisect(t, 1, 0.0090, 0.006, 0.012, 2e-4);
  bisect(t, 2, 0.0093, 0.006, 0.012, 2e-4);
  bisect(t, 3, 0.0087, 0.006, 0.012, 2e-4);
  t.push_back(fluid(3, 0.0070));  // below its arrested trials: a lapse, or noise
  const ThresholdEstimate e = estimate_threshold(t, 1000);
  EXPECT_EQ(e.method, "profile likelihood");
  EXPECT_TRUE(e.noise_fitted);
  EXPECT_GT(e.noise, 0.0);  // the fluid trial below seed 3's arrests is read as noise
  EXPECT_NEAR(e.Fs, 0.009, 0.0006);
  FitOptions lapse_only;
  lapse_only.within_seed_noise = false;
  const ThresholdEstimate l = estimate_threshold(t, 1000, lapse_only);
  EXPECT_EQ(l.method, "profile likelihood");
  EXPECT_FALSE(l.noise_fitted);
  EXPECT_NEAR(l.Fs, 0.009, 0.0006);
  int non_monotone = 0;
  for (const SeedBracket& b : e.brackets) non_monotone += b.non_monotone;
  EXPECT_EQ(non_monotone, 1);
}

TEST(ThresholdEstimate, LateArrestsMoveFsWithTrialLengthAndAreMarked) {
  // At 500 tau half the seeds still flow at forces where they arrest by 1000: F_s(T) rises.
  std::vector<ThresholdTrial> t;
  for (int s = 1; s <= 6; ++s) {
    t.push_back(arrested(s, 0.006, 100));
    t.push_back(arrested(s, 0.008, 700 + 10 * s));  // arrests only after T_max / 2
    t.push_back(fluid(s, 0.010));
  }
  const HorizonEstimates h = estimate_over_horizons(t);
  EXPECT_DOUBLE_EQ(h.T_max, 1000);
  ASSERT_GE(h.at.size(), 2u);
  EXPECT_DOUBLE_EQ(h.at.back().horizon, 1000);
  EXPECT_GT(h.at.back().Fs, 0.008);
  EXPECT_FALSE(h.converged);
  EXPECT_NE(h.convergence_note.find("not converged in T"), std::string::npos);
}

TEST(ThresholdEstimate, ConvergedWhenArrestsComeEarly) {
  std::vector<ThresholdTrial> t;
  for (int s = 1; s <= 6; ++s) {
    t.push_back(arrested(s, 0.006 + 1e-4 * s, 50));
    t.push_back(fluid(s, 0.0095 + 1e-4 * s));
  }
  const HorizonEstimates h = estimate_over_horizons(t);
  EXPECT_TRUE(h.converged);
  EXPECT_EQ(h.at.size(), 4u);  // T_max/8 ... T_max all answer
}

// One seed's fluid trial below its arrest was extended to twice the trials' length (as a
// bisection extends it) and arrested late: only that trial reaches T_max = 2000, where every
// other fluid verdict is censored and no interval can be had. The point's answer is at
// T = 1000, the longest T with an interval, over all six seeds, and its convergence is judged
// there (against T = 500); F_s(T) still lists T_max.
TEST(ThresholdEstimate, AnExtendedTrialAloneAtTMaxDoesNotTakeTheAnswerAway) {
  std::vector<ThresholdTrial> t;
  for (int s = 1; s <= 6; ++s) {
    t.push_back(arrested(s, 0.0070 + 2e-4 * s, 50));
    t.push_back(fluid(s, 0.0090 + 2e-4 * s));
  }
  t.push_back(arrested(1, 0.0085, 1500, 2000));  // seed 1: fluid at 1000, arrested at 1500
  const HorizonEstimates h = estimate_over_horizons(t);
  EXPECT_DOUBLE_EQ(h.T_max, 2000);
  EXPECT_DOUBLE_EQ(h.at.back().horizon, 2000);
  EXPECT_FALSE(h.at.back().statistical);
  const ThresholdEstimate& answer = h.at[h.headline];
  EXPECT_DOUBLE_EQ(answer.horizon, 1000);
  EXPECT_EQ(answer.seeds, 6);
  EXPECT_TRUE(answer.statistical) << answer.note;
  EXPECT_TRUE(h.converged) << h.convergence_note;
  const json j = threshold_point_json(t);
  EXPECT_EQ(j["T"], 1000);
  EXPECT_EQ(j["T_max"], 2000);
  EXPECT_EQ(j["seeds"], 6);
  EXPECT_EQ(j["by_T"].back()["T"], 2000);
}

TEST(Survival, KaplanMeierByHand) {
  // Arrests at 10, 30, 40; one trial censored (fluid) at 20.
  std::vector<ThresholdTrial> t = {arrested(1, 0.01, 10), fluid(2, 0.01, 20), arrested(3, 0.01, 30),
                                   arrested(4, 0.01, 40)};
  const auto curves = survival_by_force(t);
  ASSERT_EQ(curves.size(), 1u);
  const auto& p = curves[0].points;
  ASSERT_EQ(p.size(), 5u);
  EXPECT_DOUBLE_EQ(p[1].S, 0.75);
  EXPECT_EQ(p[2].censored, 1);
  EXPECT_DOUBLE_EQ(p[2].S, 0.75);
  EXPECT_DOUBLE_EQ(p[3].S, 0.375);
  EXPECT_DOUBLE_EQ(p[4].S, 0.0);
  // Greenwood at t = 10: d/(n(n-d)) = 1/12; band on log(-log S)
  const double ls = std::log(0.75), half = 1.959963984540054 * std::sqrt(1.0 / 12) / -ls;
  EXPECT_NEAR(p[1].low, std::exp(-std::exp(std::log(-ls) + half)), 1e-12);
  EXPECT_NEAR(p[1].high, std::exp(-std::exp(std::log(-ls) - half)), 1e-12);
  EXPECT_LT(p[1].low, 0.75);
  EXPECT_GT(p[1].high, 0.75);
}

TEST(ThresholdLikelihood, ConditionalThetaOfABracketIsTheTruncatedNormal) {
  std::vector<ThresholdTrial> t = {arrested(1, -1.0, 1), fluid(1, 1.0)};
  const auto seeds = seed_data(t, 1000);
  ASSERT_EQ(seeds.size(), 1u);
  // N(0, 1) truncated to [-1, 1): mean 0, variance 1 - 2 phi(1) / (2 Phi(1) - 1) = 0.291125...
  const Moments m = conditional_theta(seeds[0], 0.0, 1.0);
  const double lapse_share = 1e-2;  // the lapse puts a little weight outside the bracket
  EXPECT_NEAR(m.mean, 0.0, 1e-12);
  EXPECT_NEAR(m.variance, 0.2911250, lapse_share * 5);
  EXPECT_NEAR(arrest_probability(seeds[0], 0.0, 0.0, 1.0), 0.5, 1e-12);
}

// The bootstrap's resample: n seeds drawn with replacement, each draw a seed of its own with
// all of one original seed's trials, renumbered in order; the same generator state, the same
// draw.
TEST(SeedBootstrap, ResampleDrawsWholeSeedsWithReplacement) {
  std::vector<ThresholdTrial> t;
  bisect(t, 11, 0.009, 0.004, 0.016, 1e-3);
  bisect(t, 12, 0.010, 0.004, 0.016, 5e-4);
  bisect(t, 13, 0.011, 0.004, 0.016, 2e-3);
  std::map<std::int64_t, std::vector<double>> original;
  for (const ThresholdTrial& x : t) original[x.seed].push_back(x.F);
  std::mt19937_64 a(7), b(7);
  bool repeated = false;
  for (int r = 0; r < 50; ++r) {
    const std::vector<ThresholdTrial> s = resample_seeds(t, a);
    EXPECT_EQ(s.size(), resample_seeds(t, b).size());
    std::map<std::int64_t, std::vector<double>> drawn;
    for (const ThresholdTrial& x : s) drawn[x.seed].push_back(x.F);
    ASSERT_EQ(drawn.size(), 3u);
    std::set<std::vector<double>> which;
    for (const auto& [seed, fs] : drawn) {
      EXPECT_TRUE(seed >= 0 && seed < 3) << seed;
      bool one_of = false;
      for (const auto& [o, ofs] : original) one_of = one_of || ofs == fs;
      EXPECT_TRUE(one_of) << "seed " << seed << " is no original seed's trials";
      which.insert(fs);
    }
    repeated = repeated || which.size() < 3;
  }
  EXPECT_TRUE(repeated) << "50 draws of 3 seeds never drew one seed twice";
}

}  // namespace
}  // namespace wetsweep
