#include "report/collapse.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "estimate/threshold_fit.h"

namespace wetsweep {

double scaling_variable(double phi, double eps, double phi_rcp, double alpha) {
  return -std::log(std::sqrt(2.0 * eps)) * std::pow(phi / (phi_rcp - phi), alpha);
}

LinearFit fit_prefactor(std::vector<CollapsePoint>& points) {
  LinearFit f;
  const int all = static_cast<int>(points.size());
  if (all < 1) return f;
  std::vector<int> fitted;
  std::string left_out;
  for (int i = 0; i < all; ++i) {
    if (points[i].y_se > 0) {
      fitted.push_back(i);
    } else {
      const wetstore::StatePoint& sp = points[i].state_point;
      left_out += fmt::format("{}{} phi {:g} eps {:g} L {:g}", left_out.empty() ? "" : ", ",
                              points[i].study, sp.phi, sp.epsilon, sp.L);
    }
  }
  const bool weighted = fitted.size() >= 2;
  if (!weighted) {
    fitted.resize(all);
    for (int i = 0; i < all; ++i) fitted[i] = i;
  }
  f.n = static_cast<int>(fitted.size());
  Eigen::VectorXd x(f.n), y(f.n), w = Eigen::VectorXd::Ones(f.n);
  for (int k = 0; k < f.n; ++k) {
    const CollapsePoint& p = points[fitted[k]];
    x[k] = p.x;
    y[k] = p.y;
    if (weighted) w[k] = 1 / (p.y_se * p.y_se);
  }
  const double sxx = (w.array() * x.array() * x.array()).sum();
  f.B = (w.array() * x.array() * y.array()).sum() / sxx;
  const Eigen::VectorXd r = y - f.B * x;
  f.rms = std::sqrt(r.squaredNorm() / f.n);
  if (weighted) {
    f.weighting = "intervals";
    const double chi2 = (w.array() * r.array() * r.array()).sum();
    f.chi2_per_dof = f.n > 1 ? chi2 / (f.n - 1) : 0.0;
    f.B_se = std::sqrt(std::max(1.0, f.chi2_per_dof) / sxx);
    if (f.n < all)
      f.note = fmt::format("{} of {} points have no statistical interval and are left out of the "
                           "fit: {}",
                           all - f.n, all, left_out);
  } else {
    f.weighting = "scatter";
    f.note = fmt::format("{} of {} points have no statistical interval; unweighted over all, B's "
                         "error from the scatter",
                         all - static_cast<int>(std::count_if(points.begin(), points.end(),
                                                              [](const CollapsePoint& p) { return p.y_se > 0; })),
                         all);
    f.B_se = f.n > 1 ? std::sqrt(r.squaredNorm() / (f.n - 1) / sxx) : 0.0;
  }
  const double t = f.n > 1 ? student_t975(f.n - 1) : std::numeric_limits<double>::infinity();
  f.B_low = f.B - t * f.B_se;
  f.B_high = f.B + t * f.B_se;
  for (CollapsePoint& p : points) {
    p.fit = f.B * p.x;
    p.residual = p.y - p.fit;
    p.weighted = false;
  }
  if (weighted)
    for (int i : fitted) points[i].weighted = true;
  return f;
}

FreeFit fit_free(const std::vector<CollapsePoint>& points) {
  FreeFit f;
  f.n = static_cast<int>(points.size());
  std::set<double> phis;
  double phi_max = 0;
  for (const auto& p : points) {
    phis.insert(p.state_point.phi);
    phi_max = std::max(phi_max, p.state_point.phi);
  }
  if (f.n < 4 || phis.size() < 2) {
    f.note = "needs at least 4 state points at 2 or more packing fractions";
    return f;
  }
  // Parameters p = (B, phi_rcp, alpha); model y = B l (phi / (phi_rcp - phi))^alpha. Residuals
  // in units of each point's standard error where every point has one (as fit (1)).
  const bool weighted =
      std::all_of(points.begin(), points.end(), [](const CollapsePoint& q) { return q.y_se > 0; });
  f.weighting = weighted ? "intervals" : "scatter";
  Eigen::Vector3d p(0.45, std::max(0.84, phi_max + 0.01), 0.5);
  auto residuals = [&](const Eigen::Vector3d& q, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    r.resize(f.n);
    if (J) J->resize(f.n, 3);
    for (int i = 0; i < f.n; ++i) {
      const auto& pt = points[i];
      const double phi = pt.state_point.phi;
      const double l = -std::log(std::sqrt(2.0 * pt.state_point.epsilon));
      const double g = phi / (q[1] - phi);
      const double m = q[0] * l * std::pow(g, q[2]);
      const double u = weighted ? 1 / pt.y_se : 1.0;
      r[i] = (pt.y - m) * u;
      if (J) {  // derivatives of the model (r = y - m, so J = -dm/dq)
        (*J)(i, 0) = -m / q[0] * u;
        (*J)(i, 1) = m * q[2] / (q[1] - phi) * u;  // dm/dphi_rcp = -m alpha / (phi_rcp - phi)
        (*J)(i, 2) = -m * std::log(g) * u;
      }
    }
  };
  double lambda = 1e-3;
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  residuals(p, r, &J);
  double cost = r.squaredNorm();
  for (f.iterations = 0; f.iterations < 200; ++f.iterations) {
    const Eigen::Matrix3d JtJ = J.transpose() * J;
    const Eigen::Vector3d g = J.transpose() * r;
    Eigen::Matrix3d M = JtJ;
    M.diagonal() += lambda * JtJ.diagonal();
    const Eigen::Vector3d step = M.ldlt().solve(-g);
    Eigen::Vector3d trial = p + step;
    if (trial[1] <= phi_max + 1e-6) trial[1] = 0.5 * (p[1] + phi_max);  // stay above the data
    Eigen::VectorXd rt;
    Eigen::MatrixXd Jt;
    residuals(trial, rt, &Jt);
    if (std::isfinite(rt.squaredNorm()) && rt.squaredNorm() < cost) {
      const double gain = cost - rt.squaredNorm();
      p = trial;
      r = rt;
      J = Jt;
      cost = r.squaredNorm();
      lambda = std::max(lambda / 3, 1e-12);
      if (gain < 1e-14 * std::max(cost, 1e-30) || step.norm() < 1e-12) {
        f.converged = true;
        break;
      }
    } else {
      lambda *= 4;
      if (lambda > 1e12) {
        f.converged = step.norm() < 1e-8;
        break;
      }
    }
  }
  f.B = p[0];
  f.phi_rcp = p[1];
  f.alpha = p[2];
  {  // the rms in units of y, whatever the weighting
    double sum = 0;
    for (int i = 0; i < f.n; ++i) {
      const double e = weighted ? r[i] * points[i].y_se : r[i];
      sum += e * e;
    }
    f.rms = std::sqrt(sum / f.n);
  }
  if (f.n > 3) {
    // Weighted: the intervals propagated, widened by the Birge ratio where the scatter exceeds
    // them; unweighted: from the scatter.
    const double s2 = weighted ? std::max(1.0, cost / (f.n - 3)) : cost / (f.n - 3);
    const Eigen::Matrix3d cov = s2 * (J.transpose() * J).inverse();
    f.B_se = std::sqrt(cov(0, 0));
    f.phi_rcp_se = std::sqrt(cov(1, 1));
    f.alpha_se = std::sqrt(cov(2, 2));
  }
  if (!f.converged) f.note = "Levenberg-Marquardt did not converge";
  return f;
}

}  // namespace wetsweep
