// The default time step follows from the accuracy ladder: the verdict rule (ladder_verdict.h)
// on hand-made rungs, and on the ladder run committed in docs/accuracy_ladder.csv, whose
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

// The committed full ladder (L = 18, 1000 tau per capillary rung): its verdict is the engine's
// default dt for the ladder's capillary scene, for both integrators and both exponents.
TEST(LadderVerdict, EngineDefaultsFollowTheCommittedLadder) {
  const auto rungs = read_ladder_csv(std::string(TEST_SOURCE_DIR) + "/../docs/accuracy_ladder.csv");
  const auto verdicts = ladder_verdicts(rungs);
  ASSERT_EQ(verdicts.size(), 4u);
  for (const LadderVerdict& v : verdicts) {
    SCOPED_TRACE(v.integrator + " a = " + std::to_string(v.exponent));
    RunSpec spec;
    spec.model.L = 18;
    spec.model.phi = 0.7;
    spec.model.epsilon = 0.01;
    spec.model.exponent = v.exponent;
    spec.numerics.integrator = v.integrator;
    ASSERT_GT(v.dt, 0.0);
    EXPECT_NEAR(Engine(spec).dt(), v.dt, 1e-9 * v.dt);
    EXPECT_GE(v.dt_dvy, v.dt_balance);  // <Delta v_y> is never the tighter bound here
  }
}

}  // namespace
}  // namespace wetsim
