#include "report/collapse.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <set>

namespace wetsweep {

double scaling_variable(double phi, double eps, double phi_rcp, double alpha) {
  return -std::log(std::sqrt(2.0 * eps)) * std::pow(phi / (phi_rcp - phi), alpha);
}

LinearFit fit_prefactor(std::vector<CollapsePoint>& points) {
  LinearFit f;
  f.n = static_cast<int>(points.size());
  if (f.n < 1) return f;
  Eigen::VectorXd x(f.n), y(f.n);
  for (int i = 0; i < f.n; ++i) {
    x[i] = points[i].x;
    y[i] = points[i].y;
  }
  // Ordinary least squares through the origin (the seeds' standard errors are often zero at
  // this resolution, so they make poor weights); the error comes from the scatter.
  const Eigen::MatrixXd A = x;
  f.B = A.colPivHouseholderQr().solve(y)(0);
  const Eigen::VectorXd r = y - f.B * x;
  f.rms = std::sqrt(r.squaredNorm() / f.n);
  f.B_se = f.n > 1 ? std::sqrt(r.squaredNorm() / (f.n - 1) / x.squaredNorm()) : 0.0;
  for (int i = 0; i < f.n; ++i) {
    points[i].fit = f.B * x[i];
    points[i].residual = r[i];
  }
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
  // Parameters p = (B, phi_rcp, alpha); model y = B l (phi / (phi_rcp - phi))^alpha.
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
      r[i] = pt.y - m;
      if (J) {  // derivatives of the model (r = y - m, so J = -dm/dq)
        (*J)(i, 0) = -m / q[0];
        (*J)(i, 1) = m * q[2] / (q[1] - phi);  // dm/dphi_rcp = -m alpha / (phi_rcp - phi)
        (*J)(i, 2) = -m * std::log(g);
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
  f.rms = std::sqrt(cost / f.n);
  if (f.n > 3) {
    const Eigen::Matrix3d cov = (cost / (f.n - 3)) * (J.transpose() * J).inverse();
    f.B_se = std::sqrt(cov(0, 0));
    f.phi_rcp_se = std::sqrt(cov(1, 1));
    f.alpha_se = std::sqrt(cov(2, 2));
  }
  if (!f.converged) f.note = "Levenberg-Marquardt did not converge";
  return f;
}

}  // namespace wetsweep
