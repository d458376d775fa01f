// Bridge events placed inside the step (numerics.bridge_events = "exact", the default with
// verlet; integrate/exact_bridge_events.h): a rupture dissipates eps to rounding at any dt and
// any speed, momentum is kept exactly, a collision loses eps, and the energy balance of a
// sheared wet packing becomes second order in dt where booking events at the step's end
// ("step") leaves it first order.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

#include "two_body.h"

namespace wetsim {
namespace {

using testing::add_disk;
using testing::place_lattice;
using testing::Scene;

void note(const std::string& key, double value) {
  std::cout << "  [measured] " << key << " = " << value << "\n";
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

struct PullResult {
  double lost = 0;  // kinetic energy before - after: the pair has no potential at either end
  double eps = 0;
  double momentum = 0;  // total x momentum at the end (0 at the start)
  std::uint64_t ruptures = 0;
};

// A bridged pair of species a, b, just touching, flying apart at relative speed V along a
// line at 30 degrees (so both coordinates and the minimum image take part). eps is 0.01, or
// half the relative kinetic energy where that is smaller, so that every pair ruptures.
PullResult pull_apart(const std::string& timing, int a, int b, double V, double dt) {
  const DiskSpecies sp(1.4, 100.0, 0.01, 0.3);
  const double m0 = sp.mass(a), m1 = sp.mass(b), mu = m0 * m1 / (m0 + m1);
  const double eps = std::min(0.01, 0.25 * mu * V * V);
  // Hertz: the 1e-12 overlap that makes the bridge form at t = 0 pushes with C delta^1.5,
  // nothing; under a = 1/2 its C sqrt(delta) = 1e-4 would add ~1e-4 dt of work.
  Scene sc(20.0, eps, 1.5, true);
  sc.numerics.bridge_events = timing;
  const double sigma = sp.radius(a) + sp.radius(b) - 1e-12;  // touching: the bridge forms at t = 0
  const double ex = std::cos(M_PI / 6), ey = std::sin(M_PI / 6);
  const double c = 19.5;  // near the box edge: the pair straddles the periodic boundary
  add_disk(sc.s, a, c - m1 / (m0 + m1) * sigma * ex, c - m1 / (m0 + m1) * sigma * ey,
           -V * m1 / (m0 + m1) * ex, -V * m1 / (m0 + m1) * ey);
  add_disk(sc.s, b, c + m0 / (m0 + m1) * sigma * ex, c + m0 / (m0 + m1) * sigma * ey,
           V * m0 / (m0 + m1) * ex, V * m0 / (m0 + m1) * ey);
  sc.start("verlet", dt);
  const double e0 = sc.kinetic();
  const long steps = static_cast<long>(std::ceil(2.0 * eps / (0.1 * V * dt))) + 10;
  for (long k = 0; k < steps && sc.totals.ruptures == 0; ++k) sc.step();
  for (int k = 0; k < 5; ++k) sc.step();  // free flight after the rupture changes nothing
  PullResult r;
  r.lost = e0 - sc.kinetic();
  r.eps = eps;
  r.momentum = sc.momentum_x();
  r.ruptures = sc.totals.ruptures;
  return r;
}

TEST(ExactBridgeEvents, RuptureDissipatesEpsAtEverySpeedAndStep) {
  double worst = 0, worst_step = 0;
  for (const auto& [a, b] : {std::pair{kSmall, kSmall}, std::pair{kSmall, kLarge}}) {
    for (double V : {0.1, 0.3, 1.0, 3.0}) {
      for (double dt : {1e-4, 5e-4, 1e-3, 5e-3}) {
        const PullResult r = pull_apart("exact", a, b, V, dt);
        ASSERT_EQ(r.ruptures, 1u) << "V " << V << " dt " << dt;
        const double rel = std::fabs(r.lost - r.eps) / r.eps;
        EXPECT_LT(rel, 1e-6) << "species " << a << b << " V " << V << " dt " << dt;
        EXPECT_LT(std::fabs(r.momentum), 1e-14);
        worst = std::max(worst, rel);
        const PullResult old = pull_apart("step", a, b, V, dt);
        worst_step = std::max(worst_step, std::fabs(old.lost - old.eps) / old.eps);
      }
    }
  }
  note("exact_worst_relative_error", worst);
  note("step_worst_relative_error", worst_step);
  // The end-of-step booking this replaces is off by O(V dt / s_c): far outside 1e-6.
  EXPECT_GT(worst_step, 1e-2);
}

// A head-on collision: the bridge forms at the touch, the repulsion bounces the pair, the
// bridge ruptures at s_c. Returns (loss - eps) / eps.
double collision_loss_error(const std::string& timing, double dt, double exponent) {
  Scene sc(20.0, 0.01, exponent, true);
  sc.numerics.bridge_events = timing;
  testing::place_head_on(sc, kSmall, kLarge, 0.05, 0.05);
  sc.start("verlet", dt);
  const double e0 = sc.kinetic();
  const long steps = static_cast<long>(5.0 / dt);
  for (long k = 0; k < steps && sc.totals.ruptures == 0; ++k) sc.step();
  for (int k = 0; k < 5; ++k) sc.step();
  EXPECT_EQ(sc.totals.ruptures, 1u);
  EXPECT_EQ(sc.totals.formed, 1u);
  return (e0 - sc.kinetic() - 0.01) / 0.01;
}

// With the Hertz law (smooth at the touch) the collision loses eps to the repulsion's own
// second-order error. With a = 1/2 the repulsion itself has an event at the touch: its force
// C sqrt(delta) rises with infinite slope, and Verlet's impulse over the touching step falls
// short by about C sqrt(v) dt^(3/2) / 6, a per cent of eps at dt = 1e-3, of either sign with
// where the touch falls in the step. That error is the force law's, not the bridge's, so it is
// measured here, not bounded.
TEST(ExactBridgeEvents, CollisionLosesEps) {
  for (double dt : {1e-4, 1e-3, 5e-3}) {
    const double hertz = collision_loss_error("exact", dt, 1.5);
    const double hertz_step = collision_loss_error("step", dt, 1.5);
    std::ostringstream key;
    key << "collision_dt" << dt;
    note(key.str() + "_hertz_exact_rel_err", hertz);
    note(key.str() + "_hertz_step_rel_err", hertz_step);
    note(key.str() + "_sqrt_exact_rel_err", collision_loss_error("exact", dt, 0.5));
    note(key.str() + "_sqrt_step_rel_err", collision_loss_error("step", dt, 0.5));
    EXPECT_LT(std::fabs(hertz), 2e-4) << dt;
    EXPECT_LT(std::fabs(hertz), 1e-2 * std::fabs(hertz_step)) << dt;
  }
}

// 144 disks in L = 12.5 (phi 0.744), bridges on, field F_e = 0.05 driving them, T = 10: the
// energy balance's residual |E_kin + E_pot + bridge losses - injected - E(0)| against dt.
double balance_residual(const std::string& timing, double exponent, double dt) {
  Scene sc(12.5, 0.01, exponent, true);
  sc.numerics.bridge_events = timing;
  sc.env.F_e = 0.05;
  place_lattice(sc, 12, 0.02, 0.3, 7);
  sc.start("verlet", dt);
  const double e0 = sc.energy();
  double loss = 0;
  const long steps = std::lround(10.0 / dt);
  for (long k = 0; k < steps; ++k) loss += sc.step().bridge_loss;
  EXPECT_GT(sc.totals.ruptures, 100u);
  return std::fabs(sc.energy() + loss - sc.s.injected - e0) / sc.s.injected;
}

TEST(ExactBridgeEvents, EnergyBalanceBecomesSecondOrder) {
  for (double exponent : {1.5, 0.5}) {
    const double dts[] = {2e-3, 1e-3, 5e-4};
    double ex[3], st[3];
    for (int k = 0; k < 3; ++k) {
      ex[k] = balance_residual("exact", exponent, dts[k]);
      st[k] = balance_residual("step", exponent, dts[k]);
      std::ostringstream key;
      key << "a" << exponent << "_dt" << dts[k];
      note(key.str() + "_exact_residual", ex[k]);
      note(key.str() + "_step_residual", st[k]);
    }
    const double order_exact = std::log2(ex[0] / ex[2]) / 2,
                 order_step = std::log2(st[0] / st[2]) / 2;
    note("a" + std::to_string(exponent) + "_order_exact", order_exact);
    note("a" + std::to_string(exponent) + "_order_step", order_step);
    EXPECT_LT(order_step, 1.2);  // the end-of-step booking: first order
    EXPECT_LT(ex[1], st[1] / 20);
    // Hertz: second order. a = 1/2: the repulsion's own touch (see CollisionLosesEps) adds
    // an O(dt^1.5) term per contact, which the bridges no longer hide.
    EXPECT_GT(order_exact, exponent == 1.5 ? 1.7 : 1.3);
  }
}

}  // namespace
}  // namespace wetsim
