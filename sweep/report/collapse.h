// The data collapse of Eq. (15): F_s L / (8 eps) against the scaling variable
//   x = -ln sqrt(2 eps) sqrt(phi / (phi_rcp - phi)),
// with two least-squares fits (Eigen): (1) y = B x with phi_rcp = 0.84 as in the paper, B with
// its standard error, a 95 % interval and the residual of every point, weighted by the points'
// intervals where every point has one (the threshold model's 95 % interval of F_s, read as
// +-1.96 standard errors); (2) y = B (-ln sqrt(2 eps))
// (phi / (phi_rcp - phi))^alpha with B, phi_rcp and alpha free (Levenberg-Marquardt), each
// with its standard error from the covariance s^2 (J^T J)^-1.
#pragma once

#include <string>
#include <vector>

#include "state_point.h"

namespace wetsweep {

struct CollapsePoint {
  std::string study;
  std::string point_json;  // the study's label of the point (its threshold model's key)
  wetstore::StatePoint state_point;
  int n = 0;
  double Fs = 0, Fs_se = 0;
  double y = 0, y_se = 0;  // F_s L / (8 eps) and its standard error (0: none known)
  // The threshold model's 95 % interval of y where the point has one (else y_low = y_high = y),
  // and where y comes from: "threshold model" or "mean over runs".
  double y_low = 0, y_high = 0;
  std::string source = "mean over runs";
  // Whether [y_low, y_high] (or y_se) is a statistical interval: false for a threshold model's
  // fallback (the hull of its seeds' brackets) and for a point without an error.
  bool statistical = false;
  bool weighted = false;  // whether fit (1) weighed it (set by fit_prefactor)
  double x = 0;         // the scaling variable at phi_rcp = 0.84
  double fit = 0;       // B x of fit (1)
  double residual = 0;  // y - B x
};

struct LinearFit {
  double B = 0, B_se = 0, rms = 0;
  double B_low = 0, B_high = 0;  // 95 %: B -+ t_{n-1} B_se
  int n = 0;
  // "intervals": weights 1 / y_se^2 over the points with a statistical interval (at least
  // two), B_se = sqrt(max(1, chi^2 / (n - 1)) / sum w x^2) (the intervals propagated, widened by
  // the Birge ratio where the scatter exceeds them); the points without one are left out of the
  // fit and named in `note` (a bracket hull weighed as an interval would dominate B).
  // "scatter": ordinary least squares over every point, B_se from the scatter, because fewer
  // than two points have an interval. n counts the points fitted.
  std::string weighting;
  std::string note;
  double chi2_per_dof = 0;  // weighted only
};

struct FreeFit {
  bool converged = false;
  double B = 0, B_se = 0, phi_rcp = 0, phi_rcp_se = 0, alpha = 0, alpha_se = 0, rms = 0;
  int n = 0, iterations = 0;
  std::string weighting;  // as LinearFit's
  std::string note;       // why there is no fit, when there is none
};

// B of fit (1) by a bootstrap over each point's seeds (collapse --bootstrap N): per replicate,
// every point with a threshold model gets its seeds resampled (seed_bootstrap.h) and its F_s
// refitted, the others keep their y, and B is the unweighted least-squares slope through the
// origin; the percentile interval of the replicates. It sees only the seeds each point has:
// with few (min_seeds) it is narrower than the truth, which is why it stands beside fit (1).
struct PrefactorBootstrap {
  int replicates = 0;  // used
  int skipped = 0;     // where some point's resample gave no estimate
  int resampled_points = 0, min_seeds = 0;
  double B_low = 0, B_median = 0, B_high = 0;  // 2.5, 50 and 97.5 percentiles
};

double scaling_variable(double phi, double eps, double phi_rcp = 0.84, double alpha = 0.5);

// Fit (1) through the origin; fills fit and residual of each point. Needs n >= 2.
LinearFit fit_prefactor(std::vector<CollapsePoint>& points);
// Fit (2). Needs n >= 4 and at least two distinct phi.
FreeFit fit_free(const std::vector<CollapsePoint>& points);

}  // namespace wetsweep
