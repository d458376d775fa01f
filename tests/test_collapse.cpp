// The fits behind `wetsweep collapse`: on data made from Eq. (14)-(15) with known constants
// they must give those constants back; with scatter, B's standard error must cover it.
#include <gtest/gtest.h>

#include <cmath>

#include "report/collapse.h"
#include "report/eq15.h"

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

}  // namespace
}  // namespace wetsweep
