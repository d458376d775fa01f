// The default time step follows from the accuracy ladder: the verdict rule (ladder_verdict.h)
// on hand-made rungs, and on the ladder run committed in tests/data/accuracy_ladder.csv, whose
// verdict the engine's default dt must reproduce for every integrator and exponent.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "engine/engine.h"
#include "tools/ladder_verdict.h"

namespace wetsim {
namespace {

LadderRung rung(double dt, double dvy, double se, double balance, bool stable = true) {
  return {"verlet", 0.5, dt, stable, dvy, se, balance};
}

TEST(LadderVerdict, LargestRungWithinBothTolerances) {
  // <Delta v_y> holds to 4e-3 (0.5 % off), the balance only to 1e-3 (0.8 %).
  const std::vector<LadderRung> r{rung(8e-3, 1.030, 0.001, 0.060), rung(4e-3, 1.005, 0.001, 0.03),
                                  rung(2e-3, 1.002, 0.001, 0.016), rung(1e-3, 1.001, 0.001, 0.008),
                                  rung(5e-4, 1.000, 0.001, 0.004)};
  const auto v = ladder_verdicts(r);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].reference_dt, 5e-4);
  EXPECT_EQ(v[0].dt_dvy, 4e-3);
  EXPECT_EQ(v[0].dt_balance, 1e-3);
  EXPECT_EQ(v[0].dt, 1e-3);
}

TEST(LadderVerdict, NoiseWidensTheToleranceAndAFailureEndsTheWalk) {
  // 1.8 % off with 1.1 % combined noise passes (two standard errors); a rung above an unstable
  // or failing one never counts, even if its own numbers look good.
  const std::vector<LadderRung> r{rung(1e-2, 1.000, 0.008, 0.001),
                                  rung(5e-3, 0.900, 0.008, 0.001, false),
                                  rung(2e-3, 1.018, 0.008, 0.001), rung(1e-3, 1.000, 0.008, 0.001)};
  const auto v = ladder_verdicts(r);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].dt_dvy, 2e-3);
  EXPECT_EQ(v[0].dt_balance, 2e-3);
  const std::vector<LadderRung> quiet{rung(2e-3, 1.018, 0.001, 0.001),
                                      rung(1e-3, 1.000, 0.001, 0.001)};
  EXPECT_EQ(ladder_verdicts(quiet)[0].dt_dvy, 1e-3);  // 1.8 % is signal when the noise is 0.14 %
}

TEST(LadderVerdict, UnreadableCsvNamesTheFile) {
  const std::string path = ::testing::TempDir() + "/not_a_ladder.csv";
  std::ofstream(path) << "a,b\n1,2\n";
  try {
    read_ladder_csv(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

FsRung fs(double L, double dt, int n, double Fs, double se, double tol = 2.5e-4, int failed = 0,
          double balance = 1e-3) {
  return {L, dt, n, Fs, se, tol, failed, balance};
}

TEST(FsLadderVerdict, LargestDtThatAgreesAtEveryL) {
  // L = 18 agrees up to 5e-3; L = 40 only up to 2.5e-3 (5e-3 is 2.8 combined errors off).
  const std::vector<FsRung> r{fs(18, 5e-3, 4, 0.0092, 0.0002),   fs(18, 2.5e-3, 4, 0.0093, 0.0002),
                              fs(18, 5e-4, 4, 0.0094, 0.0002),   fs(40, 5e-3, 4, 0.0050, 0.0001),
                              fs(40, 2.5e-3, 4, 0.0046, 0.0001), fs(40, 5e-4, 4, 0.0045, 0.0001)};
  const FsVerdict v = fs_ladder_verdict(r);
  EXPECT_EQ(v.dt_Fs, 2.5e-3);
  EXPECT_EQ(v.dt_balance, 5e-3);
  EXPECT_EQ(v.dt, 2.5e-3);
  EXPECT_EQ(v.sizes, (std::vector<double>{18, 40}));
}

TEST(FsLadderVerdict, TheTrialsBalanceAndFailuresBoundTheStep) {
  // F_s agrees at every rung, but the 2.5e-3 trials closed the balance only to 2 %, and at
  // 5e-3 a trial stopped on a guard: the balance allows 1e-3, whatever F_s says.
  const std::vector<FsRung> r{
      fs(18, 5e-3, 4, 0.009, 0, 2.5e-4, 1, 0.012), fs(18, 2.5e-3, 4, 0.009, 0, 2.5e-4, 0, 0.02),
      fs(18, 1e-3, 4, 0.009, 0, 2.5e-4, 0, 0.0016), fs(18, 5e-4, 4, 0.009, 0, 2.5e-4, 0, 0.0004)};
  const FsVerdict v = fs_ladder_verdict(r);
  EXPECT_EQ(v.dt_Fs, 5e-3);
  EXPECT_EQ(v.dt_balance, 1e-3);
  EXPECT_EQ(v.dt, 1e-3);
}

TEST(FsLadderVerdict, SeedsOnOneValueStillCarryTheBisectionResolution) {
  // Four seeds on one value have se 0; the resolution tol / 2 stands in: one tolerance apart
  // is 1.41 combined resolutions (agrees), two apart are 2.83 (do not).
  const double tol = 2.5e-4;
  EXPECT_EQ(
      fs_ladder_verdict({fs(18, 1e-3, 4, 0.00925, 0, tol), fs(18, 5e-4, 4, 0.009, 0, tol)}).dt_Fs,
      1e-3);
  EXPECT_EQ(
      fs_ladder_verdict({fs(18, 1e-3, 4, 0.0095, 0, tol), fs(18, 5e-4, 4, 0.009, 0, tol)}).dt_Fs,
      0.0);
  // A rung without an F_s (no chain closed) ends the walk.
  EXPECT_EQ(fs_ladder_verdict({fs(18, 2e-3, 4, 0.009, 0, tol), fs(18, 1e-3, 0, 0, 0, tol),
                               fs(18, 5e-4, 4, 0.009, 0, tol)})
                .dt_Fs,
            0.0);
}

// The committed ladders: the accuracy ladder (L = 18, 1000 tau per capillary rung) gives each
// integrator's energy-balance bound and, except for verlet at a = 1/2, its <Delta v_y> bound;
// for verlet at a = 1/2 (exact bridge events, the default) the F_s ladder (L = 18 and 40, four
// seeds per rung) replaces <Delta v_y>, whose 1000-tau average is too noisy to tell 1 % at the
// rungs that matter, and adds the balance of its trials, arrested ones included. Their verdict
// is the engine's default dt for that scene.
TEST(LadderVerdict, EngineDefaultsFollowTheCommittedLadders) {
  const std::string docs = std::string(TEST_SOURCE_DIR) + "/data/";  // written by the ladders
  const auto verdicts = ladder_verdicts(read_ladder_csv(docs + "accuracy_ladder.csv"));
  const FsVerdict fs_verdict = fs_ladder_verdict(read_fs_ladder_csv(docs + "fs_dt_ladder.csv"));
  ASSERT_EQ(fs_verdict.sizes, (std::vector<double>{18, 40}));
  ASSERT_EQ(verdicts.size(), 6u);  // verlet, verlet-step, gear5 at a = 1/2 and 3/2
  for (const LadderVerdict& v : verdicts) {
    SCOPED_TRACE(v.integrator + " a = " + std::to_string(v.exponent));
    RunSpec spec;
    spec.model.L = 18;
    spec.model.phi = 0.7;
    spec.model.epsilon = 0.01;
    spec.model.exponent = v.exponent;
    set_ladder_integrator(spec.numerics, v.integrator);
    const bool by_fs = v.integrator == "verlet" && v.exponent == 0.5;
    const double dt = by_fs ? std::min(fs_verdict.dt, v.dt_balance) : v.dt;
    ASSERT_GT(dt, 0.0);
    EXPECT_NEAR(Engine(spec).dt(), dt, 1e-9 * dt);
  }
}

}  // namespace
}  // namespace wetsim
