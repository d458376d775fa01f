// The fits behind `wetsweep collapse`: on data made from Eq. (14)-(15) with known constants
// they must give those constants back; with scatter, B's standard error must cover it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "report/collapse.h"
#include "report/eq15.h"
#include "report/hysteresis.h"
#include "estimate/threshold_fit.h"
#include "estimate/threshold_likelihood.h"
#include "report/reports.h"
#include "report/threshold_report.h"

namespace wetsweep {
namespace {

std::vector<CollapsePoint> synthetic(double B, double phi_rcp, double alpha, double noise) {
  std::vector<CollapsePoint> pts;
  int k = 0;
  for (double phi : {0.55, 0.62, 0.70, 0.76, 0.80, 0.82}) {
    for (double eps : {0.005, 0.01, 0.05, 0.1}) {
      CollapsePoint p;
      p.state_point = {phi, eps, 18};
      p.n = 5;
      const double wiggle = noise * std::sin(1.7 * ++k);  // deterministic "scatter"
      p.y = B * scaling_variable(phi, eps, phi_rcp, alpha) * (1 + wiggle);
      p.x = scaling_variable(phi, eps);
      pts.push_back(p);
    }
  }
  return pts;
}

TEST(Collapse, PrefactorOfExactDataIsExact) {
  auto pts = synthetic(0.45, 0.84, 0.5, 0.0);
  const LinearFit f = fit_prefactor(pts);
  EXPECT_NEAR(f.B, 0.45, 1e-12);
  EXPECT_NEAR(f.B_se, 0.0, 1e-12);
  for (const auto& p : pts) EXPECT_NEAR(p.residual, 0.0, 1e-12);
  // Eq. (15) itself: y = B x means F_s = eq15_Fs.
  const wetstore::StatePoint& sp = pts[0].state_point;
  EXPECT_NEAR(pts[0].y * 8 * sp.epsilon / sp.L, eq15_Fs(sp.phi, sp.epsilon, sp.L), 1e-15);
}

TEST(Collapse, PrefactorErrorCoversScatter) {
  auto pts = synthetic(0.45, 0.84, 0.5, 0.1);
  const LinearFit f = fit_prefactor(pts);
  EXPECT_GT(f.B_se, 0.0);
  EXPECT_LT(std::fabs(f.B - 0.45), 3 * f.B_se);
  EXPECT_LT(f.B_se, 0.02);
}

// Weighted by the points' intervals: B is the inverse-variance estimate sum(w x y) / sum(w x^2)
// and, where the scatter is within the intervals, B_se = 1 / sqrt(sum(w x^2)) (the intervals
// propagated); where the scatter exceeds them it is widened by the Birge ratio.
TEST(Collapse, PrefactorWeightedByIntervalsPropagatesThem) {
  std::vector<CollapsePoint> pts(3);
  const double x[] = {1.0, 2.0, 3.0}, y[] = {0.46, 0.89, 1.36}, se[] = {0.01, 0.02, 0.04};
  double sxy = 0, sxx = 0;
  for (int i = 0; i < 3; ++i) {
    pts[i].x = x[i];
    pts[i].y = y[i];
    pts[i].y_se = se[i];
    sxy += x[i] * y[i] / (se[i] * se[i]);
    sxx += x[i] * x[i] / (se[i] * se[i]);
  }
  const LinearFit f = fit_prefactor(pts);
  EXPECT_EQ(f.weighting, "intervals");
  EXPECT_NEAR(f.B, sxy / sxx, 1e-14);
  double chi2 = 0;
  for (int i = 0; i < 3; ++i) chi2 += std::pow((y[i] - f.B * x[i]) / se[i], 2);
  EXPECT_NEAR(f.chi2_per_dof, chi2 / 2, 1e-12);
  EXPECT_NEAR(f.B_se, std::sqrt(std::max(1.0, chi2 / 2) / sxx), 1e-14);
  EXPECT_NEAR(f.B_high - f.B, 4.302653 * f.B_se, 1e-6);  // t_{0.975, 2}
  // Scatter far beyond the intervals: the Birge ratio widens B_se.
  pts[1].y = 1.2;
  const LinearFit g = fit_prefactor(pts);
  EXPECT_GT(g.chi2_per_dof, 1.0);
  EXPECT_GT(g.B_se, 1 / std::sqrt(sxx) * 1.5);
  // One point without an interval (a bracket hull, say): left out of the weights and named,
  // B from the other two alone; it used to turn the whole fit to the scatter.
  pts[1].y = 0.89;
  pts[2].y_se = 0;
  pts[2].study = "demo";
  pts[2].state_point = {0.7, 0.01, 18};
  const LinearFit h = fit_prefactor(pts);
  EXPECT_EQ(h.weighting, "intervals");
  EXPECT_EQ(h.n, 2);
  const double b2 = (x[0] * y[0] / (se[0] * se[0]) + x[1] * y[1] / (se[1] * se[1])) /
                    (x[0] * x[0] / (se[0] * se[0]) + x[1] * x[1] / (se[1] * se[1]));
  EXPECT_NEAR(h.B, b2, 1e-14);
  EXPECT_NE(h.note.find("1 of 3 points have no statistical interval and are left out of the fit: "
                        "demo phi 0.7 eps 0.01 L 18"),
            std::string::npos)
      << h.note;
  EXPECT_TRUE(pts[0].weighted && pts[1].weighted && !pts[2].weighted);
  EXPECT_NEAR(pts[2].residual, y[2] - h.B * x[2], 1e-14);  // still drawn against the fit
  // Only one point with an interval: nothing to weigh against; unweighted over all, said so.
  pts[1].y_se = 0;
  const LinearFit u = fit_prefactor(pts);
  EXPECT_EQ(u.weighting, "scatter");
  EXPECT_EQ(u.n, 3);
  EXPECT_NE(u.note.find("2 of 3 points have no statistical interval"), std::string::npos) << u.note;
}

// The weighted B's 95 % interval covers the true B at about the nominal rate when the points
// scatter by their standard errors (normal draws, fixed seed, 400 collapses of 8 points).
TEST(Collapse, WeightedPrefactorIntervalCovers) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z;
  int covered = 0;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    std::vector<CollapsePoint> pts(8);
    for (int i = 0; i < 8; ++i) {
      pts[i].x = 1 + 0.5 * i;
      pts[i].y_se = 0.01 * (1 + i % 3);
      pts[i].y = 0.45 * pts[i].x + pts[i].y_se * z(rng);
    }
    const LinearFit f = fit_prefactor(pts);
    covered += f.B_low <= 0.45 && 0.45 <= f.B_high;
  }
  // Nominal 95 %; the Birge ratio's max(1, .) makes it a little conservative.
  EXPECT_GE(covered, 0.93 * n);
  EXPECT_LE(covered, 0.995 * n);
}

// The demo's case (issue 34): three packing fractions, two ramp seeds each; at phi 0.70 both
// seeds closed on one ramp step [0.0085, 0.009]. Read as an interval, that step's hull would
// carry almost all the weight of B (its standard error 12x smaller than the neighbours'); the
// bracketed t that replaces it counts the two seeds, so the point weighs no more than what two
// seeds allow, and B's bootstrap over the seeds stands beside the weighted fit.
TEST(Collapse, AFallbackOnOneStepDoesNotDominateB) {
  struct Seeds { double phi; double bracket[2][2]; };
  const Seeds points[] = {{0.65, {{0.0060, 0.0065}, {0.0070, 0.0075}}},
                          {0.70, {{0.0085, 0.0090}, {0.0085, 0.0090}}},
                          {0.75, {{0.0120, 0.0125}, {0.0130, 0.0135}}}};
  ReportedPoints reported;
  std::map<std::string, nlohmann::json> models;
  std::map<std::pair<std::string, std::string>, PointModelData> data;
  for (const Seeds& p : points) {
    const std::string key = nlohmann::json{{"model.phi", p.phi}}.dump();
    PointModelData d;
    d.ramp = true;
    d.horizon = 1;
    double sum = 0;
    for (int s = 0; s < 2; ++s) {
      d.trials.push_back({s + 1, p.bracket[s][0], 1, true, 0});
      d.trials.push_back({s + 1, p.bracket[s][1], 1, false, -1});
      sum += 0.5 * (p.bracket[s][0] + p.bracket[s][1]);
    }
    models[key] = estimate_json(estimate_threshold(d.trials, 1, model_fit_options(d)));
    data[{"demo", key}] = d;
    wetstore::PointSummary ps;
    ps.point_json = key;
    ps.state_point = {p.phi, 0.01, 18};
    ps.n_Fs = 2;
    ps.Fs_mean = sum / 2;
    reported.points.push_back(ps);
  }
  std::vector<CollapsePoint> pts;
  add_collapse_points("demo", reported, models, pts);
  ASSERT_EQ(pts.size(), 3u);
  const double scale = 18 / (8 * 0.01);
  // What two seeds anywhere in one step of 0.0005 allow: t_1 / sqrt(2) times their standard
  // deviation 0.0005 / sqrt(2) on each side.
  const double allowed = student_t975(1) / 2 * 0.0005 * scale;
  const std::string middle = nlohmann::json{{"model.phi", 0.70}}.dump();
  EXPECT_EQ(models[middle]["method"], "bracketed t");
  EXPECT_TRUE(pts[1].statistical);
  EXPECT_GE(pts[1].y_high - pts[1].y, allowed - 1e-12);
  // The weight each point has in B: w x^2 over the sum.
  const auto shares = [](const std::vector<CollapsePoint>& q) {
    std::vector<double> w;
    double total = 0;
    for (const CollapsePoint& p : q) total += p.x * p.x / (p.y_se * p.y_se);
    for (const CollapsePoint& p : q) w.push_back(p.x * p.x / (p.y_se * p.y_se) / total);
    return w;
  };
  std::vector<CollapsePoint> hull = pts;  // the hull read as an interval, as it once was
  hull[1].y_se = 0.0005 * scale / (2 * kZ975);
  EXPECT_GT(shares(hull)[1], 0.9);
  // Its seeds are at most one step apart, its neighbours' two steps apart: it may weigh more
  // than each of them, never nearly all.
  EXPECT_LT(shares(pts)[1], 0.7);
  const LinearFit f = fit_prefactor(pts);
  EXPECT_EQ(f.weighting, "intervals");
  EXPECT_EQ(f.n, 3);
  const PrefactorBootstrap b = bootstrap_prefactor(pts, data, 200);
  EXPECT_EQ(b.replicates + b.skipped, 200);
  EXPECT_EQ(b.resampled_points, 3);
  EXPECT_LE(b.B_low, b.B_median);
  EXPECT_LE(b.B_median, b.B_high);
  EXPECT_LT(b.B_low, b.B_high);  // the seeds of phi 0.65 and 0.75 differ: B moves with them
}

TEST(Collapse, FreeFitRecoversPhiRcpAndAlpha) {
  // Not the starting values, so the fit has to move.
  const std::vector<CollapsePoint> pts = synthetic(0.52, 0.86, 0.62, 0.0);
  const FreeFit f = fit_free(pts);
  ASSERT_TRUE(f.converged) << f.note;
  EXPECT_NEAR(f.B, 0.52, 1e-6);
  EXPECT_NEAR(f.phi_rcp, 0.86, 1e-6);
  EXPECT_NEAR(f.alpha, 0.62, 1e-6);
}

TEST(Collapse, FreeFitNeedsEnoughPoints) {
  std::vector<CollapsePoint> pts = synthetic(0.45, 0.84, 0.5, 0.0);
  pts.resize(3);
  EXPECT_FALSE(fit_free(pts).converged);
  EXPECT_FALSE(fit_free(pts).note.empty());
}

// A point's mean over runs comes with its 95 % interval by Student's t over n - 1 degrees of
// freedom (two ramps: 12.7 standard errors each side), never +-1.96 se; none for one run.
TEST(Collapse, AMeanOverRunsHasItsStudentTInterval) {
  wetstore::PointSummary p;
  p.point_json = "{}";
  p.state_point = {0.7, 0.01, 18};
  p.n_Ff = 2;
  p.Ff_mean = 0.01;
  p.Ff_se = 0.001;
  p.n_Fs = 3;
  p.Fs_mean = 0.008;
  p.Fs_se = 0.0002;
  const nlohmann::json j = state_point_json(p);
  EXPECT_NEAR(j["Ff_low"].get<double>(), 0.01 - 12.706205 * 0.001, 1e-12);
  EXPECT_NEAR(j["Ff_high"].get<double>(), 0.01 + 12.706205 * 0.001, 1e-12);
  EXPECT_NEAR(j["Fs_mean_low"].get<double>(), 0.008 - 4.302653 * 0.0002, 1e-12);
  EXPECT_NE(j["mean_interval"].get<std::string>().find("t_{n-1}"), std::string::npos);
  p.n_Ff = 1;
  p.n_Fs = 1;
  const nlohmann::json one = state_point_json(p);
  EXPECT_FALSE(one.contains("Ff_low"));
  EXPECT_FALSE(one.contains("Fs_mean_low"));
  EXPECT_FALSE(one.contains("mean_interval"));
}

// The hysteresis width of a point: each run's own F_f - F_s (the same packing), their mean
// with Student's t interval over n - 1 degrees of freedom; withheld runs and runs without both
// forces left out; one run, a width and no interval.
TEST(Hysteresis, EachRunsOwnWidthThenTheMeanWithItsTInterval) {
  std::vector<wetstore::RunRecord> runs;
  std::map<std::string, wetstore::RunResult> results;
  const auto add = [&](const std::string& id, const std::string& point, double Fs, double Ff) {
    wetstore::RunRecord r;
    r.run_id = id;
    r.point_json = point;
    r.state = wetstore::RunState::kDone;
    runs.push_back(r);
    wetstore::RunResult res;
    res.run_id = id;
    if (Fs > 0) res.F_s = wetstore::CriticalValue{Fs, Fs, Fs};
    if (Ff > 0) res.F_f = wetstore::CriticalValue{Ff, Ff, Ff};
    results[id] = res;
  };
  add("a", "P", 0.010, 0.020);
  add("b", "P", 0.011, 0.022);
  add("c", "P", 0.012, 0.021);
  add("d", "P", 0.013, 0.0);    // no F_f: left out
  add("e", "P", 0.001, 0.100);  // withheld: left out
  add("f", "Q", 0.010, 0.030);  // one run
  const auto h = hysteresis_points(runs, results, {{"e", "its files fail verification"}});
  ASSERT_EQ(h.size(), 2u);
  const nlohmann::json& p = h.at("P");
  EXPECT_EQ(p["n"], 3);
  EXPECT_NEAR(p["width"].get<double>(), 0.010, 1e-15);
  const double se = 0.001 / std::sqrt(3.0);  // widths 0.010, 0.011, 0.009: sample sd 0.001
  EXPECT_NEAR(p["se"].get<double>(), se, 1e-15);
  EXPECT_NEAR(p["low"].get<double>(), 0.010 - 4.302653 * se, 1e-9);
  EXPECT_NEAR(p["high"].get<double>(), 0.010 + 4.302653 * se, 1e-9);
  const nlohmann::json& q = h.at("Q");
  EXPECT_EQ(q["n"], 1);
  EXPECT_NEAR(q["width"].get<double>(), 0.020, 1e-15);
  EXPECT_TRUE(q["low"].is_null());
  EXPECT_EQ(q["interval"], "none: one run");
}

}  // namespace
}  // namespace wetsweep
