// Preparation protocols and forcing stages (docs/architecture.md, "Protocols and forcing"):
// protocol II tempers with bridges and drag before the field; a run can start from another run's
// stored snapshot exactly; a drag quench removes the thermal motion; the stages run in order.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>

#include "engine/engine.h"
#include "io/h5_run_file.h"
#include "small_runs.h"
#include "spec/spec_json.h"

namespace wetsim {
namespace {

void run_all(Engine& e, OutputBuffer* keep = nullptr) {
  e.advance([&] {
    if (keep) {
      auto& p = e.state().pending;
      keep->series.insert(keep->series.end(), p.series.begin(), p.series.end());
      keep->steps.insert(keep->steps.end(), p.steps.begin(), p.steps.end());
      keep->snapshots.insert(keep->snapshots.end(), p.snapshots.begin(), p.snapshots.end());
    }
    e.state().pending.clear();
    return false;
  });
}

// Runs `spec` to its end and stores its output as run.h5 in a fresh folder (the snapshot
// another run starts from); the rows are kept for comparison. Returns the file.
std::string stored_run(const RunSpec& spec, const std::string& name, OutputBuffer& rows) {
  Engine e(spec);
  e.initialise();
  run_all(e, &rows);
  const std::string file = testing::fresh_dir(name) + "/run.h5";
  h5_create_run_file(file, e.header(canonical_spec_string(spec)));
  h5_append(file, rows, RowCounts{});
  return file;
}

TEST(Protocols, ProtocolTwoTempersWithBridgesBeforeTheField) {
  RunSpec s = testing::small_ramp_spec("verlet");
  s.preparation.protocol = "II";
  s.preparation.temper_time = 20;
  Engine e(s);
  e.initialise();
  std::uint64_t tempered = 0;
  e.advance([&] {
    e.state().pending.clear();
    if (e.state().phase == Phase::kTemper) {
      ++tempered;
      const Environment env = e.environment();
      EXPECT_TRUE(env.bridges);
      EXPECT_GT(env.drag, 0.0);
      EXPECT_EQ(env.F_e, 0.0);
    }
    return e.state().phase == Phase::kForcing;
  });
  ASSERT_EQ(e.state().phase, Phase::kForcing);
  EXPECT_EQ(tempered, steps_for(20, e.dt()));  // exactly temper_time with bridges and drag
  EXPECT_EQ(e.state().step - e.state().forcing_start, 0u);
}

TEST(Protocols, ProtocolOneSwitchesBridgesAndFieldOnTogether) {
  Engine e(testing::small_ramp_spec("verlet"));
  e.initialise();
  e.advance([&] {
    e.state().pending.clear();
    if (e.state().phase != Phase::kForcing) {
      EXPECT_FALSE(e.environment().bridges);
    }
    return e.state().phase == Phase::kForcing;
  });
  const Environment env = e.environment();
  EXPECT_TRUE(env.bridges);
  EXPECT_DOUBLE_EQ(env.F_e, 0.04);
  EXPECT_EQ(env.drag, 0.0);
}

TEST(Protocols, StartFromStoredSnapshotIsExact) {
  const RunSpec a_spec = testing::small_ramp_spec("verlet");
  OutputBuffer rows;
  const std::string file = stored_run(a_spec, "snapshot_start", rows);

  RunSpec b_spec = a_spec;
  b_spec.preparation.protocol = "snapshot";
  b_spec.preparation.snapshot_file = file;
  b_spec.preparation.snapshot_frame = -1;
  Engine b(b_spec);
  b.initialise_from_snapshot(h5_read_snapshot(file, -1));
  EXPECT_EQ(b.state().phase, Phase::kForcing);
  const SnapshotFrame fa = rows.snapshots.back(), fb = b.snapshot();
  ASSERT_EQ(fa.position.size(), fb.position.size());
  EXPECT_EQ(std::memcmp(fa.position.data(), fb.position.data(), 8 * fa.position.size()), 0);
  EXPECT_EQ(std::memcmp(fa.velocity.data(), fb.velocity.data(), 8 * fa.velocity.size()), 0);
  EXPECT_EQ(fa.bridges, fb.bridges);
  EXPECT_FALSE(fa.bridges.empty());
  run_all(b);
  EXPECT_EQ(b.state().phase, Phase::kDone);

  // A snapshot of another box size is refused, naming the file.
  RunSpec c_spec = b_spec;
  c_spec.model.L = 14;
  Engine c(c_spec);
  try {
    c.initialise_from_snapshot(h5_read_snapshot(file, -1));
    ADD_FAILURE() << "snapshot of another box accepted";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find(file), std::string::npos) << err.what();
  }
}

// Branches of one solidified snapshot differ only by preparation.velocity_noise drawn from
// their seeds: positions and bridges stay, the kick has the asked spread and no net momentum.
TEST(Protocols, VelocityNoiseKicksASnapshotWithoutNetMomentum) {
  const RunSpec a_spec = testing::small_ramp_spec("verlet");
  OutputBuffer rows;
  const std::string file = stored_run(a_spec, "snapshot_noise", rows);
  const SnapshotFrame stored = rows.snapshots.back();

  auto start = [&](std::uint64_t seed, double sigma) {
    RunSpec b = a_spec;
    b.preparation.protocol = "snapshot";
    b.preparation.snapshot_file = file;
    b.preparation.seed = seed;
    b.preparation.velocity_noise = sigma;
    auto e = std::make_unique<Engine>(b);
    e->initialise_from_snapshot(h5_read_snapshot(file, -1));
    return e;
  };
  const double sigma = 1e-3;
  auto b1 = start(1, sigma), b2 = start(2, sigma);
  const SnapshotFrame f1 = b1->snapshot(), f2 = b2->snapshot();
  EXPECT_EQ(std::memcmp(f1.position.data(), stored.position.data(), 8 * f1.position.size()), 0);
  EXPECT_EQ(f1.bridges, stored.bridges);
  const State& s1 = b1->state();
  const DiskSpecies& sp = b1->forces().species();
  double px = 0, py = 0, sum2 = 0;
  for (std::size_t i = 0; i < s1.size(); ++i) {
    const double m = sp.mass(s1.species[i]);
    const double kx = f1.velocity[2 * s1.id[i]] - stored.velocity[2 * s1.id[i]];
    const double ky = f1.velocity[2 * s1.id[i] + 1] - stored.velocity[2 * s1.id[i] + 1];
    px += m * kx;
    py += m * ky;
    sum2 += kx * kx + ky * ky;
  }
  EXPECT_NEAR(px, 0.0, 1e-15);
  EXPECT_NEAR(py, 0.0, 1e-15);
  const double spread = std::sqrt(sum2 / (2.0 * static_cast<double>(s1.size())));
  EXPECT_NEAR(spread, sigma, 0.15 * sigma);  // ~130 disks: 260 components
  EXPECT_NE(std::memcmp(f1.velocity.data(), f2.velocity.data(), 8 * f1.velocity.size()), 0);
  // The same seed gives the same kick: a branch is reproducible.
  const SnapshotFrame f1again = start(1, sigma)->snapshot();
  EXPECT_EQ(std::memcmp(f1.velocity.data(), f1again.velocity.data(), 8 * f1.velocity.size()), 0);
}

TEST(Protocols, DragQuenchRemovesTheMotionAndStagesRunInOrder) {
  RunSpec s = testing::small_ramp_spec("gear5");
  const ForcingStage fluid = testing::fixed_stage(0.05, 10);
  ForcingStage quench;
  quench.schedule = "quench";
  quench.duration = 15;
  quench.drag = 2.0;
  s.forcing.stages = {fluid, quench};
  Engine e(s);
  e.initialise();
  OutputBuffer rows;
  run_all(e, &rows);
  ASSERT_EQ(e.state().finished_steps.size(), 2u);
  EXPECT_EQ(e.state().finished_steps[0].kind, static_cast<int>(StepKind::kFixed));
  EXPECT_EQ(e.state().finished_steps[1].kind, static_cast<int>(StepKind::kQuench));
  // Kinetic energy at the end of the fluid stage vs after the quench.
  double ke_fluid = 0, ke_end = 0;
  for (const SeriesRow& r : rows.series) {
    if (std::fabs(r.t - 10.0) < 1e-9) ke_fluid = r.kinetic;
    ke_end = r.kinetic;
  }
  EXPECT_GT(ke_fluid, 0.0);
  EXPECT_LT(ke_end, 1e-4 * ke_fluid);
  EXPECT_GT(rows.series.back().drag_dissipated, 0.0);
}

}  // namespace
}  // namespace wetsim
