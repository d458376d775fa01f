// `wetsim bench floor` (sim/tools/arithmetic_floor.h) times loops that must compute what it
// says they compute, else its floor would be the cost of something else: the a = 1/2 law
// C sqrt(sigma - r) / r per lane, and the gathered partners' force components. Each loop's sum
// is checked against a plain scalar evaluation of the same values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "forces/full_pair_kernel.h"
#include "tools/arithmetic_floor.h"

namespace wetsim {
namespace {

using floor_kernels::kC;
using floor_kernels::kSigma;
constexpr int kGroups = 16;

std::vector<double> r2_values() {
  std::vector<double> r2(8 * kGroups);
  for (std::size_t k = 0; k < r2.size(); ++k) r2[k] = 0.8 + 0.2 * std::fmod(0.37 * k, 1.0);
  return r2;
}

double law(double r2) {
  const double r = std::sqrt(r2);
  return kC * std::sqrt(kSigma - r) / r;
}

TEST(ArithmeticFloor, LawLoopsComputeTheLaw) {
  ASSERT_TRUE(cpu_has_lanes(PairKernelLanes::kAvx512))
      << "this CPU lacks AVX-512: the floor's AVX-512 loops cannot be checked here";
  const std::vector<double> r2 = r2_values();
  double expected = 0;
  for (double v : r2) expected += law(v);
  const long reps = 3;
  expected *= reps;
  EXPECT_NEAR(floor_kernels::scalar_law(r2.data(), kGroups, reps), expected, 1e-12 * expected);
  EXPECT_NEAR(floor_kernels::avx512_law(r2.data(), kGroups, reps), expected, 1e-12 * expected);
}

TEST(ArithmeticFloor, GatherLoopsSumTheGatheredPartners) {
  ASSERT_TRUE(cpu_has_lanes(PairKernelLanes::kAvx512))
      << "this CPU lacks AVX-512: the floor's AVX-512 loops cannot be checked here";
  std::vector<double> x(64), y(64);
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = 0.45 + 0.1 * std::fmod(0.61 * k, 1.0);
    y[k] = 0.45 + 0.1 * std::fmod(0.23 * k, 1.0);
  }
  std::vector<int> partner(8 * kGroups);
  for (std::size_t k = 0; k < partner.size(); ++k) partner[k] = static_cast<int>((7 * k) % 64);
  const long reps = 2;
  double sum_d = 0, sum_f[9] = {};  // sum_f[l]: lanes 0 .. l-1 gathered, the others the row's own
  for (std::size_t k = 0; k < partner.size(); ++k) {
    const double dx = x[partner[k]] - 0.5, dy = y[partner[k]] - 0.5;
    sum_d += dx + dy;
    for (int lanes = 1; lanes <= 8; ++lanes) {
      const bool in = static_cast<int>(k % 8) < lanes;  // a masked lane keeps dx = dy = 0
      const double ex = in ? dx : 0.0, ey = in ? dy : 0.0;
      sum_f[lanes] += law(0.8 + (ex * ex + ey * ey)) * (ex + ey);
    }
  }
  EXPECT_NEAR(floor_kernels::avx512_gathers(partner.data(), x.data(), y.data(), kGroups, reps),
              reps * sum_d, 1e-12);
  for (int lanes : {5, 8}) {
    for (bool interleaved : {false, true}) {
      SCOPED_TRACE(testing::Message() << "lanes=" << lanes << " interleaved=" << interleaved);
      EXPECT_NEAR(floor_kernels::avx512_gathers_and_law(partner.data(), x.data(), y.data(), kGroups,
                                                        reps, interleaved, lanes),
                  reps * sum_f[lanes], 1e-10);
    }
  }
}

}  // namespace
}  // namespace wetsim
