// Physics at the paper's reference point (phi = 0.7, eps = 0.01, L = 18; Figs. 1, 3): below
// F_s ~ 8.7e-3 a protocol-I run arrests, well above it stays fluidized. And preparation
// reaches the target packing with its overlap and kinetic energy below the bounds, also near
// random close packing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/critical_forces.h"
#include "engine/engine.h"
#include "small_runs.h"

namespace wetsim {
namespace {

RunSpec fixed_force(double F_e, double duration) {
  RunSpec s;
  s.forcing.stages = {testing::fixed_stage(F_e, duration, 200)};
  s.output.series_every = 10;
  return s;
}

StepSummary run_to_end(Engine& e) {
  e.initialise();
  e.advance([&] {
    e.state().pending.clear();
    return false;
  });
  EXPECT_EQ(e.state().phase, Phase::kDone);
  EXPECT_EQ(e.state().finished_steps.size(), 1u);
  return e.state().finished_steps.back();
}

TEST(PhysicsSmoke, WeakForceArrests) {
  Engine e(fixed_force(0.0045, 5000));
  const StepSummary st = run_to_end(e);
  EXPECT_EQ(st.arrested, 1);
  EXPECT_LT(st.t_end, 5000.0) << "early stop never triggered";
  EXPECT_LT(std::fabs(st.dvy), 0.01);
  EXPECT_GT(e.state().pairs.bridge_count(), static_cast<std::int64_t>(e.state().size()));
}

TEST(PhysicsSmoke, StrongForceStaysFluidized) {
  Engine e(fixed_force(0.018, 300));
  const StepSummary st = run_to_end(e);
  EXPECT_EQ(st.arrested, 0);
  EXPECT_GT(st.dvy, 0.2);                  // paper Fig. 3: about 0.45 at F_e = 0.018
  EXPECT_GT(st.rupture_rate, 10.0 / 280);  // per disk: bridges break all the time when fluidized
  EXPECT_NEAR(st.dvy_harmonic, st.dvy, 0.25 * st.dvy);
}

// What preparation promises, checked without the engine's own measure: the largest overlap
// (in units of R_i + R_j) over every pair by brute force under minimum image, the kinetic
// energy and the area fraction from radii and masses computed here from the spec.
void expect_prepared(double phi, double L) {
  RunSpec s = fixed_force(0.01, 1);
  s.model.phi = phi;
  s.model.L = L;
  Engine e(s);
  e.initialise();
  e.advance([&] { return e.state().phase == Phase::kForcing; });
  ASSERT_EQ(e.state().phase, Phase::kForcing);
  const State& st = e.state();
  const double ratio = s.model.radius_ratio;
  const double radius[2] = {1.0 / (1.0 + ratio), ratio / (1.0 + ratio)};  // R_s + R_l = 1
  auto min_image = [L](double d) { return d - L * std::round(d / L); };
  double max_overlap = 0, area = 0, ke = 0;  // below jamming, relaxed without bridges: ~0
  for (std::size_t i = 0; i < st.size(); ++i) {
    const double ri = radius[st.species[i]];
    area += M_PI * ri * ri;
    ke += 0.5 * M_PI * ri * ri * (st.vx[i] * st.vx[i] + st.vy[i] * st.vy[i]);
    for (std::size_t j = i + 1; j < st.size(); ++j) {
      const double sigma = ri + radius[st.species[j]];
      const double dx = min_image(st.x[j] - st.x[i]), dy = min_image(st.y[j] - st.y[i]);
      max_overlap = std::max(max_overlap, (sigma - std::sqrt(dx * dx + dy * dy)) / sigma);
    }
  }
  EXPECT_LT(max_overlap, s.preparation.relax_max_overlap);
  EXPECT_LT(ke / static_cast<double>(st.size()), s.preparation.relax_max_kinetic);
  // N rounds phi L^2 / <a> to an even number: phi is met to within two disks' area.
  const double mean_area = 0.5 * M_PI * (radius[0] * radius[0] + radius[1] * radius[1]);
  EXPECT_LE(std::fabs(area / (L * L) - phi), 2 * mean_area / (L * L));
  EXPECT_EQ(st.size() % 2, 0u);
  int small = 0;
  for (auto sp : st.species) small += sp == kSmall;
  EXPECT_EQ(2 * small, static_cast<int>(st.size()));
}

TEST(Preparation, ReachesPhiWithOverlapBelowBound) { expect_prepared(0.70, 18); }
TEST(Preparation, NearRandomClosePacking) { expect_prepared(0.82, 18); }

TEST(CriticalForces, MidpointOfTheTransitionStep) {
  std::vector<ForcingStep> plan(2);
  plan[0].stage = 0;
  plan[0].ramp_direction = -1;
  plan[1].stage = 1;
  plan[1].ramp_direction = 1;
  std::vector<StepSummary> steps;
  auto add = [&](int stage, double F, int arrested) {
    StepSummary s;
    s.stage = stage;
    s.F_e = F;
    s.arrested = arrested;
    steps.push_back(s);
  };
  add(0, 0.012, 0);
  add(0, 0.010, 0);
  add(0, 0.008, 1);
  add(0, 0.006, 1);
  add(1, 0.006, 1);
  add(1, 0.012, 1);
  add(1, 0.014, 0);
  const CriticalForces c = critical_forces(steps, plan);
  ASSERT_TRUE(c.F_s.has_value());
  EXPECT_DOUBLE_EQ(c.F_s->estimate, 0.009);
  EXPECT_DOUBLE_EQ(c.F_s->low, 0.008);
  EXPECT_DOUBLE_EQ(c.F_s->high, 0.010);
  ASSERT_TRUE(c.F_f.has_value());
  EXPECT_DOUBLE_EQ(c.F_f->estimate, 0.013);
  steps.resize(2);  // never arrested: no F_s
  EXPECT_FALSE(critical_forces(steps, plan).F_s.has_value());
}

}  // namespace
}  // namespace wetsim
