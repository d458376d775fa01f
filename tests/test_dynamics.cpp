// Dynamics of the engine (docs/architecture.md, "The model", "Numerics") on hand-made scenes: the
// hysteretic bridge dissipates exactly eps per rupture, momentum changes only by the field's
// impulse, energy errors converge at the integrators' orders, drag and field work are accounted
// for, and the column bins read Delta v_y back.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "engine/column_bins.h"
#include "model/cosine_field.h"
#include "model/time_step.h"
#include "two_body.h"

namespace wetsim {
namespace {

using testing::add_disk;
using testing::GearMomentum;
using testing::PairView;
using testing::place_head_on;
using testing::place_lattice;
using testing::Scene;

void note(const std::string& key, double value) {
  std::cout << "  [measured] " << key << " = " << value << "\n";
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

// ---- 1. An isolated colliding pair with a bridge ---------------------------------------------

struct CollisionResult {
  double lost = 0;     // E_rel before - E_rel after the pair has separated
  double max_gap = 0;  // largest surface separation after first contact
  double max_overlap = 0;
  std::uint64_t formed = 0, ruptured = 0;
  double close_speed = 0;  // closing speed before the collision (for the O(v dt) tolerance)
};

// Disks of species a and b head-on in a box L = 20, for at most t_max; stops 0.5 tau after
// the first rupture.
CollisionResult collide(const std::string& integ, double eps, double E_rel, double dt, double t_max,
                        int a = kSmall, int b = kLarge) {
  Scene sc(20.0, eps, 0.5, true);
  place_head_on(sc, a, b, 0.05, E_rel);
  sc.start(integ, dt);
  const PairView pv{sc};
  CollisionResult r;
  r.close_speed = std::sqrt(2.0 * E_rel / pv.reduced_mass());
  const double e0 = pv.relative_kinetic();
  const auto steps = static_cast<long>(t_max / dt);
  long stop_at = steps;
  for (long k = 0; k < steps && k < stop_at; ++k) {
    sc.step();
    if (sc.totals.formed > 0) r.max_gap = std::max(r.max_gap, pv.gap());
    if (sc.totals.ruptures > 0 && stop_at == steps) stop_at = k + static_cast<long>(0.5 / dt);
  }
  r.lost = e0 - pv.relative_kinetic();
  r.formed = sc.totals.formed;
  r.ruptured = sc.totals.ruptures;
  r.max_overlap = sc.totals.max_overlap;
  return r;
}

class PairCollision : public ::testing::TestWithParam<std::string> {};

TEST_P(PairCollision, RuptureDissipatesExactlyEps) {
  const double eps = 0.01, dt = 1e-4;
  for (const int b : {kLarge, kSmall}) {  // small-large and small-small
    SCOPED_TRACE(b == kLarge ? "small-large" : "small-small");
    const CollisionResult r = collide(GetParam(), eps, 0.05, dt, 5.0, kSmall, b);
    note(GetParam() + (b == kLarge ? "_sl" : "_ss") + "_eps0.01_lost_minus_eps", r.lost - eps);
    EXPECT_EQ(r.formed, 1u);
    EXPECT_EQ(r.ruptured, 1u);
    // Formation and rupture are detected within one step of s = 0 and s = s_c: O(v dt).
    EXPECT_NEAR(r.lost, eps, 2e-4);
  }
}

TEST_P(PairCollision, BelowEpsThePairStaysBound) {
  const double eps = 0.01, E_rel = 0.005, dt = 1e-4;
  const CollisionResult r = collide(GetParam(), eps, E_rel, dt, 50.0);
  note(GetParam() + "_bound_max_gap", r.max_gap);
  EXPECT_EQ(r.formed, 1u);
  EXPECT_EQ(r.ruptured, 0u);
  EXPECT_LT(r.max_gap, eps);
  // Energy conservation while bound: the bridge's potential F_c s takes all of E_rel at the
  // turning point.
  EXPECT_NEAR(r.max_gap, E_rel, 5e-4);
}

TEST_P(PairCollision, TinyRuptureDistance) {
  const double eps = 1e-4, dt = 1e-5;
  const CollisionResult r = collide(GetParam(), eps, 0.05, dt, 2.0);
  note(GetParam() + "_eps1e-4_lost_minus_eps", r.lost - eps);
  EXPECT_EQ(r.formed, 1u);
  EXPECT_EQ(r.ruptured, 1u);
  EXPECT_NEAR(r.lost, eps, 2.5 * r.close_speed * dt);
}

TEST_P(PairCollision, FastCollision) {
  const double eps = 0.01, dt = 2e-5;
  const DiskSpecies sp(1.4, 100.0, eps, 0.3);
  const double m0 = sp.mass(kSmall), m1 = sp.mass(kLarge), mu = m0 * m1 / (m0 + m1);
  const double E_rel = 0.5 * mu * 3.0 * 3.0;  // relative speed 3
  const CollisionResult r = collide(GetParam(), eps, E_rel, dt, 2.0);
  note(GetParam() + "_fast_lost_minus_eps", r.lost - eps);
  note(GetParam() + "_fast_max_overlap", r.max_overlap);
  EXPECT_EQ(r.formed, 1u);
  EXPECT_EQ(r.ruptured, 1u);
  EXPECT_NEAR(r.lost, eps, 2e-4);
  const GuardParams guards;
  EXPECT_LT(r.max_overlap, guards.max_overlap);
  EXPECT_GT(r.max_overlap, 0.05);  // it really was a deep collision
  EXPECT_LT(E_rel, guards.max_kinetic_per_disk);
}

INSTANTIATE_TEST_SUITE_P(Integrators, PairCollision, ::testing::Values("verlet", "gear5"));

// ---- 2. Momentum ----------------------------------------------------------------------------

// 64 disks at phi ~ 0.52 with bridges on, velocities ~0.3.
void fill_momentum_scene(Scene& sc) { place_lattice(sc, 8, 0.1, 0.3, 11); }

class Momentum : public ::testing::TestWithParam<std::string> {};

TEST_P(Momentum, ChangesOnlyByTheFieldImpulse) {
  const std::string name = GetParam();
  const double dt = 1e-3;
  Scene sc(10.0, 0.01, 0.5, true);
  sc.env.F_e = 0.05;
  fill_momentum_scene(sc);
  sc.start(name, dt);
  const double px0 = sc.momentum_x(), py0 = sc.momentum_y();
  double trapezoid = 0.0, rectangle = 0.0;
  GearMomentum gear(dt, py0, sc.field_force_y());
  for (int k = 0; k < 2000; ++k) {
    const double f_old = sc.field_force_y();
    sc.step();
    const double f_new = sc.field_force_y();
    trapezoid += 0.5 * dt * (f_old + f_new);  // what Verlet's two half kicks apply
    rectangle += dt * f_new;
    gear.step(f_new);
  }
  const double dpy = sc.momentum_y() - py0;
  note(name + "_momentum_dpy", dpy);
  note(name + "_momentum_bridges_formed", static_cast<double>(sc.totals.formed));
  note(name + "_momentum_ruptures", static_cast<double>(sc.totals.ruptures));
  note(name + "_momentum_x_drift", sc.momentum_x() - px0);
  note(name + "_dpy_vs_trapezoid_rel", (dpy - trapezoid) / trapezoid);
  note(name + "_dpy_vs_rectangle_rel", (dpy - rectangle) / rectangle);
  EXPECT_GT(sc.totals.formed, 10u);  // a scene with bridges at work
  EXPECT_GT(std::fabs(dpy), 0.01);   // and a field impulse worth measuring
  EXPECT_NEAR(sc.momentum_x(), px0, 1e-12);
  EXPECT_NEAR(dpy, trapezoid, 1e-6 * std::fabs(trapezoid));
  if (name == "verlet") {
    EXPECT_NEAR(dpy, trapezoid, 1e-11 * std::fabs(trapezoid));
  }
  if (name == "gear5") {
    note("gear5_dpy_vs_replay_rel", (sc.momentum_y() - gear.momentum()) / dpy);
    EXPECT_NEAR(sc.momentum_y(), gear.momentum(), 1e-11 * std::fabs(dpy));
  }
}

TEST_P(Momentum, ConservedWithoutField) {
  Scene sc(10.0, 0.01, 0.5, true);
  fill_momentum_scene(sc);
  sc.start(GetParam(), 1e-3);
  const double px0 = sc.momentum_x(), py0 = sc.momentum_y();
  for (int k = 0; k < 2000; ++k) sc.step();
  note(GetParam() + "_no_field_momentum_drift",
       std::hypot(sc.momentum_x() - px0, sc.momentum_y() - py0));
  EXPECT_GT(sc.totals.formed, 10u);
  EXPECT_NEAR(sc.momentum_x(), px0, 1e-12);
  EXPECT_NEAR(sc.momentum_y(), py0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Integrators, Momentum, ::testing::Values("verlet", "gear5"));

// ---- 3. Energy error convergence (repulsion only) --------------------------------------------

struct EnergyTrace {
  double max_error = 0;  // max |E(t) - E(0)|
  double e0 = 0;
  double early_mean = 0, late_mean = 0;  // mean of E - E(0) over the first and last quarter
};

// 144 disks on a jittered checkerboard in L = 12.5 (phi = 0.744), velocities ~0.3.
EnergyTrace energy_trace(const std::string& integ, double exponent, double dt, double T) {
  Scene sc(12.5, 0.01, exponent, false);
  place_lattice(sc, 12, 0.02, 0.5, 5);
  sc.start(integ, dt);
  EnergyTrace tr;
  tr.e0 = sc.energy();
  const auto steps = static_cast<long>(std::lround(T / dt));
  const long quarter = steps / 4;
  for (long k = 1; k <= steps; ++k) {
    sc.step();
    const double e = sc.energy() - tr.e0;
    tr.max_error = std::max(tr.max_error, std::fabs(e));
    if (k <= quarter) tr.early_mean += e / quarter;
    if (k > steps - quarter) tr.late_mean += e / quarter;
  }
  return tr;
}

TEST(EnergyConvergence, HertzVerletIsSecondOrderGearBetter) {
  const double T = 5.0;
  const double dts[] = {4e-3, 2e-3, 1e-3};
  double v[3], g[3];
  for (int k = 0; k < 3; ++k) {
    v[k] = energy_trace("verlet", 1.5, dts[k], T).max_error;
    g[k] = energy_trace("gear5", 1.5, dts[k], T).max_error;
    std::ostringstream key;
    key << "a1.5_dt" << dts[k];
    note(key.str() + "_verlet_err", v[k]);
    note(key.str() + "_gear5_err", g[k]);
  }
  for (int k = 0; k < 2; ++k) {
    const double rv = v[k] / v[k + 1], rg = g[k] / g[k + 1];
    note("verlet_ratio_" + std::to_string(k), rv);
    note("verlet_order_" + std::to_string(k), std::log2(rv));
    note("gear5_order_" + std::to_string(k), std::log2(rg));
    EXPECT_GT(rv, 3.0);
    EXPECT_LT(rv, 5.0);
    EXPECT_GT(rg, 1.0);  // Gear's error decreases with dt
  }
  EXPECT_LT(g[2], v[2]);
}

TEST(EnergyConvergence, SqrtLawVerletBounded) {
  const double T = 20.0;
  const EnergyTrace tr = energy_trace("verlet", 0.5, 1e-3, T);
  note("a0.5_verlet_rel_max_err", tr.max_error / tr.e0);
  note("a0.5_verlet_rel_drift", (tr.late_mean - tr.early_mean) / tr.e0);
  EXPECT_LT(tr.max_error / tr.e0, 1e-2);
  EXPECT_LT(std::fabs(tr.late_mean - tr.early_mean) / tr.e0, 5e-3);
}

// ---- 4. Drag --------------------------------------------------------------------------------

struct DragResult {
  double worst = 0;      // max over steps of |v / v0 - exp(-b t / m)| / exp(-b t / m)
  double predicted = 0;  // Verlet's: b T / m (b dt / m)^2 / 12
  double balance = 0;    // (KE(0) - KE(T) - s.drag_work) / (KE(0) - KE(T))
};

DragResult drag_run(const std::string& integ, double dt, double T) {
  Scene sc(20.0, 0.01, 0.5, true);
  sc.env.drag = 1.0;
  add_disk(sc.s, kSmall, 3.0, 4.0, 0.4, -0.3);
  sc.start(integ, dt);
  const double k = sc.env.drag / sc.mass(0), ke0 = sc.kinetic();
  const auto steps = static_cast<long>(std::lround(T / dt));
  DragResult r;
  for (long n = 1; n <= steps; ++n) {
    sc.step();
    const double want = std::exp(-k * n * dt);
    r.worst = std::max(r.worst, std::fabs(sc.s.vx[0] / 0.4 - want) / want);
    r.worst = std::max(r.worst, std::fabs(sc.s.vy[0] / -0.3 - want) / want);
  }
  // Verlet's step factor (1 - k dt/2) / (1 + k dt/2) = exp(-k dt - (k dt)^3 / 12 - ...).
  r.predicted = k * T * (k * dt) * (k * dt) / 12.0;
  const double lost = ke0 - sc.kinetic();
  r.balance = (lost - sc.s.drag_work) / lost;
  return r;
}

TEST(Drag, VerletDecaysExponentiallyToSecondOrder) {
  const DragResult a = drag_run("verlet", 2e-3, 2.0), b = drag_run("verlet", 1e-3, 2.0);
  note("drag_verlet_rel_err_dt2e-3", a.worst);
  note("drag_verlet_rel_err_dt1e-3", b.worst);
  note("drag_verlet_work_balance_dt1e-3", b.balance);
  EXPECT_NEAR(a.worst, a.predicted, 0.05 * a.predicted);
  EXPECT_NEAR(b.worst, b.predicted, 0.05 * b.predicted);
  EXPECT_NEAR(a.worst / b.worst, 4.0, 0.2);
  // drag_work is the work against drag: it accounts for the kinetic energy lost, to O(dt^2).
  EXPECT_LT(std::fabs(b.balance), 1e-5);
  EXPECT_LT(std::fabs(b.balance), std::fabs(a.balance));
}

// Gear's start leaves r3..r5 = 0; with drag on that costs a one-off relative velocity error of
// about -(b dt / m)^2 / 12 that then stays constant (measured: 2.8e-7 at dt = 1e-3 for T = 0.5
// to 4), so the error is second order in dt rather than fifth.
TEST(Drag, GearDecaysExponentially) {
  const DragResult a = drag_run("gear5", 2e-3, 2.0), b = drag_run("gear5", 1e-3, 2.0);
  note("drag_gear5_rel_err_dt2e-3", a.worst);
  note("drag_gear5_rel_err_dt1e-3", b.worst);
  note("drag_gear5_order", std::log2(a.worst / b.worst));
  note("drag_gear5_work_balance_dt1e-3", b.balance);
  EXPECT_LT(b.worst, 1e-6);
  EXPECT_GT(a.worst / b.worst, 3.0);  // at least second order
  // Gear's drag_work is the trapezoid of b v^2 over each step: second order, like Verlet's
  // (a first-order quadrature was off by b dt / m = 1.8e-3 here).
  EXPECT_LT(std::fabs(b.balance), 1e-5);
}

// ---- 5. Field work --------------------------------------------------------------------------

class FieldWork : public ::testing::TestWithParam<std::string> {};

TEST_P(FieldWork, InjectedEqualsKineticGain) {
  struct Case {
    double vx, vy, L, T;
  };
  // Slow drift near the field's maximum (large gain), and fast crossings with wrap-around.
  for (const Case c : {Case{0.05, 0.0, 20.0, 20.0}, Case{0.7, 0.5, 5.0, 40.0}}) {
    Scene sc(c.L, 0.01, 0.5, true);
    sc.env.F_e = 0.05;
    add_disk(sc.s, kLarge, 0.2, 1.0, c.vx, c.vy);
    sc.start(GetParam(), 1e-3);
    const double k0 = sc.kinetic();
    const auto steps = static_cast<long>(std::lround(c.T / 1e-3));
    double scale = 0.0;
    for (long n = 0; n < steps; ++n) {
      sc.step();
      scale = std::max(scale, std::fabs(sc.kinetic() - k0));
    }
    const double gain = sc.kinetic() - k0;
    note(GetParam() + "_field_gain_vx" + std::to_string(c.vx), gain);
    note(GetParam() + "_field_injected_rel_err_vx" + std::to_string(c.vx),
         (sc.s.injected - gain) / scale);
    EXPECT_GT(scale, 1e-3);
    EXPECT_NEAR(sc.s.injected, gain, 1e-6 * scale);
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, FieldWork, ::testing::Values("verlet", "gear5"));

// ---- 6. Column bins -------------------------------------------------------------------------

State cosine_lattice(int n, double L, double A, double shift) {
  State s;
  const double a = L / n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = (i + 0.5) * a;
      add_disk(s, (i + j) % 2, x, (j + 0.5) * a, 0.0,
               A * std::cos(2.0 * std::numbers::pi * x / L) + shift);
    }
  }
  return s;
}

TEST(ColumnBinsTest, RecoverImposedCosineProfile) {
  const double L = 18.0, A = 0.37;
  const ColumnBins bins(L, 1.0);
  ASSERT_EQ(bins.count() % 2, 0);
  const double w = L / bins.count();
  EXPECT_DOUBLE_EQ(bins.width(), w);
  const double factor = std::sin(std::numbers::pi * w / L) / (std::numbers::pi * w / L);
  double dvy[2], harm[2];
  for (int k = 0; k < 2; ++k) {
    const State s = cosine_lattice(100, L, A, k == 0 ? 0.0 : 0.8);
    BinSums win, other;
    win.reset(bins.count());
    other.reset(bins.count());
    const double own = bins.sample(s, win, &other);
    dvy[k] = bins.delta_vy(win);
    harm[k] = win.harmonic_sum / static_cast<double>(win.samples);
    EXPECT_NEAR(own, dvy[k], 1e-14);
    EXPECT_EQ(bins.delta_vy(other), dvy[k]);
    EXPECT_NEAR(dvy[k], A * factor, 1e-3 * A * factor);
    EXPECT_NEAR(harm[k], A, 1e-3 * A);
    double disks = 0;
    for (int b = 0; b < bins.count(); ++b) disks += win.small_count[b] + win.large_count[b];
    EXPECT_EQ(disks, 10000.0);
  }
  note("bins_dvy_over_A_factor", dvy[0] / (A * factor));
  note("bins_harmonic_over_A", harm[0] / A);
  EXPECT_NEAR(dvy[1], dvy[0], 1e-12);  // a uniform shift of v_y drops out of Delta v_y
  EXPECT_NEAR(harm[1], harm[0], 1e-12);
}

TEST(ColumnBinsTest, ExactDiscreteMeansAndWindowAverage) {
  const double L = 18.0;
  const ColumnBins bins(L, 1.0);
  // The lattice columns x = (i + 1/2) L / 100 that fall in bins 0 and n/2, averaged exactly.
  double c0 = 0, n0 = 0, ch = 0, nh = 0;
  for (int i = 0; i < 100; ++i) {
    const double x = (i + 0.5) * L / 100;
    const double c = std::cos(2.0 * std::numbers::pi * x / L);
    if (bins.bin_of(x) == 0) {
      c0 += c;
      n0 += 1;
    }
    if (bins.bin_of(x) == bins.count() / 2) {
      ch += c;
      nh += 1;
    }
  }
  const double expect_per_A = 0.5 * (c0 / n0 - ch / nh);
  BinSums win;
  win.reset(bins.count());
  const double A1 = 0.2, A2 = -0.5;  // two samples: the window averages them
  bins.sample(cosine_lattice(100, L, A1, 0.0), win, nullptr);
  bins.sample(cosine_lattice(100, L, A2, 0.3), win, nullptr);
  EXPECT_EQ(win.samples, 2u);
  EXPECT_NEAR(bins.delta_vy(win), 0.5 * (A1 + A2) * expect_per_A, 1e-13);
  EXPECT_NEAR(win.harmonic_sum / 2.0, 0.5 * (A1 + A2), 1e-13);
  // The whole profile follows the cosine (bins off the extrema are not symmetric about their
  // centres on this lattice, hence the looser tolerance).
  const std::vector<double> v = bins.mean_vy(win), xc = bins.centres();
  for (int k = 0; k < bins.count(); ++k) {
    EXPECT_NEAR(v[k] - 0.15, 0.5 * (A1 + A2) * std::cos(2.0 * std::numbers::pi * xc[k] / L), 5e-3)
        << "bin " << k;
  }
}

}  // namespace
}  // namespace wetsim

// The default step resolves both the loaded contact and the rupture distance, with the step
// counts of the ladders for each bridge event timing (time_step.h).
TEST(DefaultTimeStep, ContactAndRuptureDistanceBothBound) {
  const wetsim::DiskSpecies sp(1.4, 100.0, 0.01, 0.3);
  using wetsim::default_time_step;
  // Events booked at the step's end (gear5, repulsion-only scenes).
  EXPECT_DOUBLE_EQ(default_time_step(sp, 0.5, 0.01, false), 1.0e-3);   // contact-bound
  EXPECT_DOUBLE_EQ(default_time_step(sp, 1.5, 0.01, false), 2.5e-4);   // rupture-bound, s_c / 40
  EXPECT_NEAR(default_time_step(sp, 1.5, 1.0, false), 7.4e-3, 1e-15);  // no bridges
  EXPECT_NEAR(default_time_step(sp, 0.5, 0.005, false), 5.0e-4, 1e-15);
  EXPECT_NEAR(default_time_step(sp, 0.5, 1e-4, false), 1.0e-5, 1e-17);
  // Exact events (verlet): a = 1/2 as with step events (the arrested trials' balance), s_c
  // at a = 3/2.
  EXPECT_DOUBLE_EQ(default_time_step(sp, 0.5, 0.01, true), 1.0e-3);
  EXPECT_NEAR(default_time_step(sp, 0.5, 1e-4, true), 1.0e-5, 1e-17);
  EXPECT_DOUBLE_EQ(default_time_step(sp, 1.5, 0.01, true), 1.0e-2);
  EXPECT_NEAR(default_time_step(sp, 1.5, 1e-3, true), 1.0e-3, 1e-17);  // rupture-bound, s_c
}
