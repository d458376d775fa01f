// Hard cases (issue 5): each gives correct physics or stops with a clear error, never NaN or
// a silently wrong number. Packings at and above random close packing (phi = 0.84, 0.85),
// head-on collisions at relative speed 1 and 3 at the default time step, a = 1/2 with far too
// large a step, a tiny rupture distance in a whole packing, and a force ten times the ramps'
// start (F_e = 0.2), which heats the bridge-dissipated fluid without bound.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/column_bins.h"
#include "engine/engine.h"
#include "model/time_step.h"
#include "small_runs.h"
#include "two_body.h"

namespace wetsim {
namespace {

RunSpec packing(double phi, double exponent, double L = 10) {
  RunSpec s;
  s.model.L = L;
  s.model.phi = phi;
  s.model.exponent = exponent;
  s.preparation.inflation_time = 20;
  s.preparation.relax_max_time = 200;
  s.forcing.stages = {testing::fixed_stage(0.02, 20)};
  s.output.series_every = 1;
  s.output.sample_every = 0.05;
  return s;
}

// Runs to the end; every series row must be finite. Returns the rows.
std::vector<SeriesRow> run_checked(Engine& e) {
  std::vector<SeriesRow> rows;
  auto take = [&] {
    for (const SeriesRow& r : e.state().pending.series) {
      EXPECT_TRUE(std::isfinite(r.dvy) && std::isfinite(r.kinetic) && std::isfinite(r.potential) &&
                  std::isfinite(r.energy_residual))
          << "t = " << r.t;
      rows.push_back(r);
    }
    e.state().pending.clear();
  };
  e.advance([&] {
    take();
    return false;
  });
  take();
  return rows;
}

class RandomClosePacking : public ::testing::TestWithParam<std::tuple<double, double>> {};

// At phi_rcp ~ 0.84 and above, soft disks cannot all be apart: a box of ~100 disks may still
// relax at 0.84, but where relaxation fails the message names model.phi and the bound to raise
// (preparation.relax_max_overlap) and gives no time-step advice (no dt helps). With the bounds
// raised the compressed packing runs with its energy balance closed: every contact forms a
// bridge at an overlap when the forcing starts, which once left the balance off by the sum
// of those overlaps (the reference energy counted bridges the first step then booked again).
TEST_P(RandomClosePacking, JamIsNamedAndTheCompressedPackingRuns) {
  const auto [phi, a] = GetParam();
  RunSpec s = packing(phi, a);
  {
    Engine e(s);
    e.initialise();
    try {
      run_checked(e);
    } catch (const InstabilityError& err) {
      const std::string what = err.what();
      EXPECT_NE(what.find("preparation.relax_max_overlap"), std::string::npos) << what;
      EXPECT_NE(what.find("model.phi"), std::string::npos) << what;
      EXPECT_NE(what.find("jamming"), std::string::npos) << what;
      EXPECT_EQ(what.find("numerics.dt"), std::string::npos) << what;
      EXPECT_EQ(err.suggested_dt, 0.0);
    }
  }
  s.preparation.relax_max_overlap = 0.1;
  s.preparation.relax_max_kinetic = 1e-6;
  Engine e(s);
  e.initialise();
  const auto rows = run_checked(e);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(e.state().phase, Phase::kDone);
  const SeriesRow& last = rows.back();
  EXPECT_LT(std::fabs(last.energy_residual),
            0.05 * (last.injected + std::fabs(last.bridge_loss)) + 1e-9);
}

INSTANTIATE_TEST_SUITE_P(PhiAndExponent, RandomClosePacking,
                         ::testing::Combine(::testing::Values(0.84, 0.85),
                                            ::testing::Values(0.5, 1.5)));

class HeadOnAtDefaultStep : public ::testing::TestWithParam<std::tuple<std::string, double>> {};

// A small and a large disk closing at speed v, bridge on, at the engine's default dt (1e-3 at
// eps = 0.01): the pair separates having lost eps to within 2 v dt, never overlapping past the
// guard. With gear5 that is the one-step resolution of formation and rupture (F_c v dt each);
// with verlet the bridge events are exact and what remains is the a = 1/2 repulsion's onset at
// the touch (about C sqrt(v) dt^1.5 / 6; studies/time_step/NOTES.md, "Exact bridge events").
TEST_P(HeadOnAtDefaultStep, LosesEpsWithinOneStepOfResolution) {
  const auto [integ, v] = GetParam();
  const double eps = 0.01;
  testing::Scene sc(20.0, eps, 0.5, true);
  const DiskSpecies sp(1.4, 100.0, eps, 0.3);
  const double m0 = sp.mass(kSmall), m1 = sp.mass(kLarge), mu = m0 * m1 / (m0 + m1);
  testing::place_head_on(sc, kSmall, kLarge, 0.05, 0.5 * mu * v * v);
  const double dt = default_time_step(sp, 0.5, eps, integ == "verlet");
  ASSERT_EQ(dt, 1e-3);
  sc.start(integ, dt);
  const testing::PairView pv{sc};
  const double e0 = pv.relative_kinetic();
  long stop_at = -1;
  for (long k = 0; k < static_cast<long>(4.0 / dt) && (stop_at < 0 || k < stop_at); ++k) {
    sc.step();
    if (sc.totals.ruptures > 0 && stop_at < 0) stop_at = k + static_cast<long>(0.5 / dt);
  }
  ASSERT_EQ(sc.totals.formed, 1u);
  ASSERT_EQ(sc.totals.ruptures, 1u);
  const double lost = e0 - pv.relative_kinetic();
  std::cout << "  [measured] " << integ << " v = " << v << ": lost - eps = " << lost - eps
            << ", max overlap " << sc.totals.max_overlap << "\n";
  EXPECT_TRUE(std::isfinite(lost));
  EXPECT_NEAR(lost, eps, 2.0 * v * dt);
  EXPECT_LT(sc.totals.max_overlap, GuardParams{}.max_overlap);
}

INSTANTIATE_TEST_SUITE_P(SpeedsAndIntegrators, HeadOnAtDefaultStep,
                         ::testing::Combine(::testing::Values("verlet", "gear5"),
                                            ::testing::Values(1.0, 3.0)));

// a = 1/2 contacts at twenty times the default step: the run stops with exit-3 material (a
// guard names the step and suggests a smaller dt) before any number is written.
TEST(HardCases, FarTooLargeStepStopsWithASmallerOne) {
  for (const char* integ : {"verlet", "gear5"}) {
    RunSpec s = packing(0.7, 0.5, 12);
    s.numerics.integrator = integ;
    s.numerics.dt = 0.02;
    s.forcing.stages[0].F_e = 0.05;
    s.forcing.stages[0].duration = 200;
    Engine e(s);
    e.initialise();
    try {
      run_checked(e);
      ADD_FAILURE() << integ << ": dt = 0.02 ran to the end";
    } catch (const InstabilityError& err) {
      EXPECT_GT(err.suggested_dt, 0.0);
      EXPECT_LT(err.suggested_dt, 0.02);
      EXPECT_NE(std::string(err.what()).find("numerics.dt"), std::string::npos) << err.what();
    }
  }
}

// eps = 1e-4 in a whole packing: the default step follows the rupture distance (s_c / 10),
// bridges form and break, and the energy balance closes as well as at eps = 0.01.
TEST(HardCases, TinyRuptureDistanceInAPacking) {
  RunSpec s = packing(0.7, 0.5, 10);
  s.model.epsilon = 1e-4;
  s.preparation.inflation_time = 2;
  s.forcing.stages[0].F_e = 0.005;
  s.forcing.stages[0].duration = 4;
  Engine e(s);
  EXPECT_NEAR(e.dt(), 1e-5, 1e-12);
  e.initialise();
  const auto rows = run_checked(e);
  ASSERT_FALSE(rows.empty());
  const SeriesRow& last = rows.back();
  EXPECT_GT(last.dissipated, 0.0);  // ruptures happened
  const double throughput = last.injected + std::fabs(last.bridge_loss);
  EXPECT_LT(std::fabs(last.energy_residual), 0.02 * throughput);
}

// F_e = 0.2 injects far more than ruptures dissipate: the fluid heats without bound (there is
// no drag during forcing), so the run must stop on a guard with its message, not return a
// number from a state that has lost its meaning.
TEST(HardCases, RunawayHeatingAtStrongForceStopsOnAGuard) {
  RunSpec s = packing(0.7, 0.5, 12);
  s.forcing.stages[0].F_e = 0.2;
  s.forcing.stages[0].duration = 400;
  Engine e(s);
  e.initialise();
  try {
    run_checked(e);
    ADD_FAILURE() << "F_e = 0.2 ran 400 tau without tripping a guard";
  } catch (const InstabilityError& err) {
    const std::string what = err.what();
    EXPECT_TRUE(what.find("guards.max_overlap") != std::string::npos ||
                what.find("guards.max_kinetic_per_disk") != std::string::npos ||
                what.find("guards.max_energy_error") != std::string::npos)
        << what;
  }
}

// A solidified packing drifting as a whole (here: every disk given v_y = 5 on top of its own,
// 12.5 x m per disk) is not a runaway: the guard looks at the motion relative to the centre of
// mass, and the run goes on with its energy balance closed.
TEST(HardCases, DriftOfTheWholePackingIsNoRunaway) {
  RunSpec s = packing(0.7, 0.5, 12);
  s.forcing.stages[0].F_e = 0.004;  // solid
  s.forcing.stages[0].duration = 30;
  Engine e(s);
  e.initialise();
  e.advance([&] {
    e.state().pending.clear();
    return e.state().phase == Phase::kForcing;
  });
  ASSERT_EQ(e.state().phase, Phase::kForcing);
  State& st = e.state();
  for (std::size_t i = 0; i < st.size(); ++i) {  // the kick is energy put in by hand: book it
    const double m = e.forces().species().mass(st.species[i]);
    st.energy_reference += 0.5 * m * ((st.vy[i] + 5.0) * (st.vy[i] + 5.0) - st.vy[i] * st.vy[i]);
    st.vy[i] += 5.0;
  }
  const auto rows = run_checked(e);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(e.state().phase, Phase::kDone);
  const double n = static_cast<double>(st.size());
  EXPECT_GT(rows.back().kinetic / n, 10.0);  // above the guard as a whole ...
  const double relative =
      rows.back().kinetic - centre_of_mass_kinetic_energy(st, e.forces().inv_mass());
  EXPECT_LT(relative / n, 0.1);  // ... but not relative to the centre of mass
  EXPECT_LT(std::fabs(rows.back().energy_residual), 0.05 * (std::fabs(rows.back().injected) + 1.0));
}

}  // namespace
}  // namespace wetsim
