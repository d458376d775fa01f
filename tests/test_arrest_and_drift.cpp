// Issue 9: a measurement that does not depend on L or on run length where the physics says
// it should not. The arrest test per disk, the early stop over a window that may still hold
// ruptures, the harmonic without the drift of the whole packing, 64-bit image counters, a
// rebuild test blind to uniform translation, empty column bins never read as fluid, the
// skin's lower bound, and a longer trial continued bit for bit from a shorter one.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "contract/checkpoint_header.h"
#include "contract/run_folder_files.h"
#include "engine/column_bins.h"
#include "engine/engine.h"
#include "io/checkpoint.h"
#include "model/cosine_field.h"
#include "small_runs.h"
#include "spec/spec_json.h"

namespace wetsim {
namespace {

using nlohmann::json;

// One fixed-force step at L = 12 (124 disks) from protocol I.
RunSpec fixed_spec(double F_e, double duration, std::uint64_t seed = 1) {
  RunSpec s = testing::small_ramp_spec("verlet");
  s.preparation.seed = seed;
  s.forcing.stages = {testing::fixed_stage(F_e, duration)};
  s.output.snapshot_every = 0;
  return s;
}

StepSummary run_one(const RunSpec& spec) {
  Engine e(spec);
  e.initialise();
  e.advance(nullptr);
  EXPECT_EQ(e.state().finished_steps.size(), 1u);
  return e.state().finished_steps.at(0);
}

std::string spec_error(const json& j) {
  try {
    spec_from_json(j);
  } catch (const SpecError& e) {
    return e.what();
  }
  return "";
}

// 1. The verdict compares ruptures per disk per tau with the threshold: it flips where the
// second half's rate per disk crosses it (the whole-system rate of spec version 1 is N = 124
// times larger and would flip there instead).
TEST(ArrestTest, VerdictFlipsAtTheRatePerDisk) {
  RunSpec s = fixed_spec(0.012, 20);
  s.forcing.arrest_dvy = 1e9;  // only the rupture rate decides
  const StepSummary base = run_one(s);
  ASSERT_GT(base.rupture_rate, 0) << "no ruptures in the second half: pick a stronger force";
  const double half_tau = 10.0;
  const double ruptures = base.rupture_rate * 124 * half_tau;
  EXPECT_NEAR(ruptures, std::round(ruptures), 1e-9) << "rate is not a count per disk per tau";
  // Just above the rate per disk: arrested (spec version 1 compared the whole system's
  // 124 times larger rate with the threshold and called this fluid); just below: fluid.
  s.forcing.arrest_rupture_rate_per_disk = base.rupture_rate * 1.001;
  EXPECT_EQ(run_one(s).arrested, 1);
  s.forcing.arrest_rupture_rate_per_disk = base.rupture_rate * 0.999;
  EXPECT_EQ(run_one(s).arrested, 0);
}

// 2. The early stop asks for a rate below the threshold over the window, not for zero
// ruptures: a packing that has just arrested still breaks a bridge now and then.
TEST(ArrestTest, EarlyStopFiresWithRupturesLeftInTheWindow) {
  RunSpec s = fixed_spec(0.004, 400);
  s.forcing.stages[0].early_stop = true;
  s.forcing.stages[0].arrested_time = 20;
  s.forcing.arrest_rupture_rate_per_disk = 0.01;  // 1.24 ruptures per tau in all
  const StepSummary st = run_one(s);
  EXPECT_EQ(st.arrested, 1);
  EXPECT_LT(st.t_end, 400);  // stopped early
  EXPECT_GT(st.rupture_rate, 0.0) << "the window held no rupture: the old rule would also stop";
  EXPECT_LT(st.rupture_rate, 0.01);
  EXPECT_NEAR(st.arrest_time, st.t_end - 20, 1e-9);
}

// 3. Old keys are refused by name, with the new one in the message.
TEST(ArrestTest, OldWholeSystemKeyIsRefusedNamingTheNewOne) {
  const std::string e = spec_error(json::parse(R"({"forcing": {"arrest_rupture_rate": 1.0}})"));
  EXPECT_NE(e.find("forcing.arrest_rupture_rate"), std::string::npos) << e;
  EXPECT_NE(e.find("arrest_rupture_rate_per_disk"), std::string::npos) << e;
  EXPECT_NE(spec_error(json::parse(R"({"spec_version": 1})")).find("arrest_rupture_rate_per_disk"),
            std::string::npos);
  // The study's refusal of the same key: tests/test_study.cpp (the driver's own tests).
}

// A state of n disks at random positions, the given v_y(x).
State random_state(int n, double L, double (*vy)(double x, double L)) {
  State s;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, L);
  for (int i = 0; i < n; ++i) {
    s.id.push_back(i);
    s.species.push_back(static_cast<std::uint8_t>(i % 2));
    s.x.push_back(u(rng));
    s.y.push_back(u(rng));
    s.vx.push_back(0.0);
    s.vy.push_back(vy(s.x.back(), L));
  }
  return s;
}

// 4. The harmonic (2/N) sum (v_y - <v_y>) cos(2 pi x / L) ignores a drift of the whole
// packing; the profile's own amplitude is still read (Delta v_y and the harmonic agree).
TEST(Observables, HarmonicIgnoresAUniformDrift) {
  const double L = 18;
  ColumnBins bins(L, 1.0);
  State drift = random_state(2000, L, [](double, double) { return 0.3; });
  BinSums w;
  w.reset(bins.count());
  EXPECT_NEAR(bins.sample(drift, w, nullptr), 0.0, 1e-14);
  // Before issue 9 this was 2 * 0.3 * <cos>, a few 1e-2 for 2000 random disks.
  EXPECT_NEAR(w.harmonic_sum, 0.0, 1e-14);
  State shear = random_state(2000, L, [](double x, double L) {
    return 0.3 + 0.1 * std::cos(2 * std::numbers::pi * x / L);
  });
  w.reset(bins.count());
  bins.sample(shear, w, nullptr);
  EXPECT_NEAR(w.harmonic_sum, 0.1, 0.01);
}

// 5. A column bin that no disk visits has no Delta v_y: the sample and the window say NaN,
// and the step's verdict is undetermined, never fluid (or arrested).
TEST(Observables, EmptyBinGivesUndeterminedNeverFluid) {
  ColumnBins bins(12, 1.0);
  State s = random_state(200, 12, [](double, double) { return 0.0; });
  for (double& x : s.x) {
    if (bins.bin_of(x) == 0) x = 3.0;  // empty the bin at x = 0
  }
  BinSums w;
  w.reset(bins.count());
  EXPECT_TRUE(std::isnan(bins.sample(s, w, nullptr)));
  EXPECT_TRUE(std::isnan(bins.delta_vy(w)));
  // In a run: bins 0.02 wide, so narrow that the one at x = 0 of an arrested packing is
  // empty for some seed. Whenever Delta v_y is undefined the verdict is undetermined.
  int undetermined = 0;
  for (std::uint64_t seed = 1; seed <= 6 && undetermined == 0; ++seed) {
    RunSpec r = fixed_spec(0.002, 20, seed);
    r.output.bin_width = 0.02;
    const StepSummary st = run_one(r);
    if (std::isnan(st.dvy)) {
      EXPECT_EQ(st.arrested, -1) << "seed " << seed;
      ++undetermined;
    } else {
      EXPECT_NE(st.arrested, -1) << "seed " << seed;
    }
  }
  EXPECT_GT(undetermined, 0) << "no seed left the bin at x = 0 empty";
}

// 6. Image counters are 64-bit and survive a checkpoint round trip beyond 2^31.
TEST(MonthSafeState, ImageCountersBeyondInt32RoundTrip) {
  Engine e(fixed_spec(0.004, 5));
  e.initialise();
  e.advance(nullptr);
  State& s = e.state();
  s.pending.clear();
  s.image_x[0] = 5'000'000'000LL;
  s.image_y[1] = -4'000'000'000LL;
  const std::string dir = testing::fresh_dir("images64");
  write_checkpoint(dir, s, 42);
  const LoadedCheckpoint c = read_checkpoint(dir + "/" + wetcontract::kCheckpointFile, 42);
  EXPECT_EQ(c.version, wetcontract::kCheckpointVersion);
  EXPECT_EQ(c.state.image_x, s.image_x);
  EXPECT_EQ(c.state.image_y, s.image_y);
  // Snapshots (H5MD image, int64 since format 3) carry them too, within one box of wrapping.
  const SnapshotFrame f = e.snapshot();
  EXPECT_NEAR(static_cast<double>(f.image[2 * s.id[0]]), 5e9, 1.0);
  EXPECT_NEAR(static_cast<double>(f.image[2 * s.id[1] + 1]), -4e9, 1.0);
}

// 6b. Format 2 (32-bit images, the old early-stop fields), written by the wetsim before
// issue 9 (commit f83f61e) mid-ramp at L = 12, is still read: the same step, disks, bridges,
// finished steps and ruptures as that wetsim's `inspect` printed for it.
TEST(MonthSafeState, FormatTwoCheckpointIsStillRead) {
  const LoadedCheckpoint c =
      read_checkpoint(std::string(TEST_SOURCE_DIR) + "/data/checkpoint_format2.bin", 0);
  EXPECT_EQ(c.version, 2u);
  EXPECT_EQ(c.spec_hash, 0xb38a93d92d28b154ULL);
  EXPECT_EQ(c.state.step, 16000u);
  EXPECT_EQ(c.state.size(), 124u);
  EXPECT_EQ(c.bridges.size(), 162u);
  EXPECT_EQ(c.state.ruptures, 6u);
  ASSERT_EQ(c.state.finished_steps.size(), 1u);
  EXPECT_EQ(c.state.finished_steps[0].kind, 1);  // the initial hold
  ASSERT_EQ(c.state.image_x.size(), 124u);
  double v2 = 0;
  for (std::size_t i = 0; i < c.state.size(); ++i)
    v2 += 0.5 * (c.state.vx[i] * c.state.vx[i] + c.state.vy[i] * c.state.vy[i]);
  EXPECT_NEAR(v2, 2.75021, 1e-5);
}

// 7. A uniform translation of the whole packing changes no pair distance: no rebuild. A
// single disk moving beyond half the skin still forces one.
TEST(MonthSafeState, UniformTranslationDoesNotRebuildTheList) {
  ModelParams model;
  model.L = 20;
  NumericsParams numerics;  // skin 0.3
  ForceField ff(ModelConstants(model, numerics.skin), model, numerics);
  State s;
  for (int i = 0; i < 100; ++i) {
    s.id.push_back(i);
    s.species.push_back(static_cast<std::uint8_t>(i % 2));
    s.x.push_back(1.0 + 2.0 * (i % 10));
    s.y.push_back(1.0 + 2.0 * (i / 10));
  }
  const std::size_t n = s.size();
  for (auto* v : {&s.vx, &s.vy, &s.fx, &s.fy, &s.field_fy}) v->assign(n, 0.0);
  s.image_x.assign(n, 0);
  s.image_y.assign(n, 0);
  ff.bind(s);
  ff.rebuild(s, false);
  Environment env;
  ff.compute(s, env);
  const std::uint64_t before = ff.rebuilds();
  for (std::size_t i = 0; i < n; ++i) {  // 0.47 >> skin / 2 = 0.15, as a drift would
    s.x[i] += 0.4;
    s.y[i] += 0.25;
  }
  ff.compute(s, env);
  EXPECT_EQ(ff.rebuilds(), before) << "a uniform translation rebuilt the list";
  s.x[7] += 0.2;  // relative motion beyond half the skin
  ff.compute(s, env);
  EXPECT_EQ(ff.rebuilds(), before + 1);
  for (std::size_t i = 0; i < n; ++i) s.y[i] += 0.3 * model.L;  // past a quarter box: wrap
  ff.compute(s, env);
  EXPECT_EQ(ff.rebuilds(), before + 2);
  for (double y : s.y) EXPECT_LT(y, model.L);
}

// 8. A skin below what a bridged pair opens in one step is refused, naming numerics.skin.
TEST(MonthSafeState, TooSmallSkinIsRefusedNamingIt) {
  const std::string e = spec_error(json::parse(R"({"numerics": {"skin": 0.001}})"));
  EXPECT_NE(e.find("numerics.skin"), std::string::npos) << e;
  EXPECT_EQ(spec_error(json::parse(R"({"numerics": {"skin": 0.01}})")), "");
}

// 9. A longer trial continued from a shorter one's state just before its verdict is bit for
// bit the longer trial run from the start (in memory; the CLI test checks run.h5).
TEST(Continuation, LongerTrialFromAShorterOneIsExact) {
  const RunSpec shorter = fixed_spec(0.012, 30), longer = fixed_spec(0.012, 60);
  State saved;
  std::vector<IdPair> bridges;
  {
    Engine e(shorter);
    e.set_before_last_verdict([&](State& s) {
      saved = s;
      bridges = s.pairs.bridge_table(s.id);
    });
    e.initialise();
    e.advance(nullptr);
    ASSERT_FALSE(saved.x.empty()) << "the hook was not called";
  }
  Engine c(longer);
  saved.pending.clear();
  c.restore(saved, bridges);
  c.continue_longer();
  c.advance(nullptr);
  Engine f(longer);
  f.initialise();
  f.advance(nullptr);
  const State &a = c.state(), &b = f.state();
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.ruptures, b.ruptures);
  ASSERT_EQ(a.finished_steps.size(), 1u);
  EXPECT_EQ(a.finished_steps[0].dvy, b.finished_steps[0].dvy);
  EXPECT_EQ(a.finished_steps[0].rupture_rate, b.finished_steps[0].rupture_rate);
  EXPECT_EQ(a.finished_steps[0].arrested, b.finished_steps[0].arrested);
  // Less than twice as long is refused: its verdict window began inside the shorter run.
  Engine bad(fixed_spec(0.012, 50));
  bad.restore(saved, bridges);
  EXPECT_THROW(bad.continue_longer(), std::invalid_argument);
}

}  // namespace
}  // namespace wetsim
