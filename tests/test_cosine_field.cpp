// The body force of Eq. (3): cos_2pi's polynomial against the C library, and CosineField::at.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "model/cosine_field.h"
#include "state/rng.h"

namespace wetsim {
namespace {

constexpr double kTol = 4e-16;

// cos(2 pi u) to about 1e-19: u - nearbyint(u) is exact in double, and the product with 2 pi
// and the cosine are taken in long double, so the reference does not carry the rounding of
// the double argument 2 pi u (up to 1.8e-15 at |u| = 3, far more than the tolerance).
long double reference(double u) {
  const long double w = static_cast<long double>(u - std::nearbyint(u));
  const long double two_pi = 6.283185307179586476925286766559005768L;
  return std::cos(two_pi * w);
}

double error_at(double u) {
  return std::fabs(static_cast<double>(static_cast<long double>(cos_2pi(u)) - reference(u)));
}

std::vector<double> special_points() {
  std::vector<double> u = {0.0,        0.25,       0.5,       0.75,     1.0,     -0.25,
                           -0.5,       -0.75,      -1.0,      2.0,      -3.0,    3.0,
                           0.125,      1.0 / 3.0,  1.0 / 6.0, 1e-300,   -1e-300, 1e3 + 0.1,
                           -1e3 - 0.1, 1e3 + 0.25, 12345.678, 1e6 + 0.3};
  for (double q : {0.25, 0.5, 0.75, -0.25, -0.5, -0.75, 1.25, 2.75}) {
    double below = q, above = q;
    for (int k = 0; k < 4; ++k) {  // the first few representable values either side
      below = std::nextafter(below, -10.0);
      above = std::nextafter(above, 10.0);
      u.push_back(below);
      u.push_back(above);
    }
    u.push_back(q - 1e-9);
    u.push_back(q + 1e-9);
  }
  return u;
}

TEST(CosineField, ReferenceIsAccurate) {
  // The long double reference must itself be good to far below the tolerance.
  ASSERT_GE(std::numeric_limits<long double>::digits, 64);
  EXPECT_NEAR(static_cast<double>(reference(1.0 / 6.0)), 0.5, 1e-18);
  EXPECT_NEAR(static_cast<double>(reference(0.125)), std::numbers::sqrt2 / 2.0, 2e-16);
}

TEST(CosineField, AgreesWithStdCosOnAMillionPoints) {
  Rng rng(7);
  double worst = 0.0, worst_u = 0.0, worst_naive = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    const double u = -3.0 + 6.0 * rng.uniform();
    const double e = error_at(u);
    if (e > worst) {
      worst = e;
      worst_u = u;
    }
    // std::cos of the double argument 2 pi u: off by the argument's rounding, |2 pi u| 2^-53.
    const double naive = std::fabs(cos_2pi(u) - std::cos(2.0 * std::numbers::pi * u));
    worst_naive = std::max(worst_naive, naive);
    ASSERT_LE(naive, kTol + 2.0 * std::numbers::pi * std::fabs(u) * 0x1.0p-52) << "u = " << u;
  }
  std::cout << "cos_2pi: worst |error| vs long double reference " << worst << " at u = " << worst_u
            << "; worst |cos_2pi - std::cos(2 pi u)| " << worst_naive << "\n";
  RecordProperty("worst_error", std::to_string(worst));
  EXPECT_LE(worst, kTol) << "at u = " << worst_u;
}

TEST(CosineField, SpecialPoints) {
  for (double u : special_points()) {
    EXPECT_LE(error_at(u), kTol) << "u = " << u;
  }
  EXPECT_EQ(cos_2pi(0.0), 1.0);
  EXPECT_EQ(cos_2pi(1.0), 1.0);
  EXPECT_EQ(cos_2pi(-2.0), 1.0);
  EXPECT_EQ(cos_2pi(0.5), -1.0);
  EXPECT_EQ(cos_2pi(-0.5), -1.0);
  EXPECT_LE(std::fabs(cos_2pi(0.25)), kTol);
  EXPECT_LE(std::fabs(cos_2pi(0.75)), kTol);
  // Even and 1-periodic, exactly (u - nearbyint(u) and |.| are exact; the dyadic u keep
  // u + 1 and 1/2 - u exact too).
  for (double u : {0.125, 0.1875, 0.3125, 0.375, 0.4375, 0.2421875, 0x1.fffffp-3}) {
    EXPECT_EQ(cos_2pi(u), cos_2pi(-u)) << u;
    EXPECT_EQ(cos_2pi(u), cos_2pi(u + 1.0)) << u;
    EXPECT_EQ(cos_2pi(u), -cos_2pi(0.5 - u)) << u;
  }
  // Values just either side of the quarter points change sign there and nowhere else.
  EXPECT_GT(cos_2pi(std::nextafter(0.25, 0.0)), 0.0);
  EXPECT_LT(cos_2pi(std::nextafter(0.25, 1.0)), 0.0);
  EXPECT_LT(cos_2pi(std::nextafter(0.75, 0.0)), 0.0);
  EXPECT_GT(cos_2pi(std::nextafter(0.75, 1.0)), 0.0);
  // Near the extrema |cos_2pi| may round to one ulp above 1 (2^-52), never more.
  for (double u : {std::nextafter(0.0, 1.0), std::nextafter(0.5, 0.0), std::nextafter(1.0, 0.0),
                   std::nextafter(0.5, 1.0), std::nextafter(-1.0, 0.0), 1e-9, 0.5 - 1e-9}) {
    EXPECT_LE(std::fabs(cos_2pi(u)), 1.0 + 0x1.0p-52) << u;
  }
}

TEST(CosineField, LargeArguments) {
  EXPECT_NEAR(cos_2pi(1e3 + 0.1), static_cast<double>(reference(1e3 + 0.1)), kTol);
  // 1000.1 is not exactly representable; the field sees its double: compare with cos(0.2 pi).
  EXPECT_NEAR(cos_2pi(1e3 + 0.1), std::cos(0.2 * std::numbers::pi), 4e-13);
  EXPECT_EQ(cos_2pi(-1e3 - 0.1), cos_2pi(1e3 + 0.1));
}

TEST(CosineField, AtIsAmplitudeTimesCosine) {
  const double L = 18.0, F_e = 0.05;
  const CosineField f{F_e, 1.0 / L};
  EXPECT_DOUBLE_EQ(f.at(0.0), F_e);
  EXPECT_DOUBLE_EQ(f.at(L), F_e);
  EXPECT_DOUBLE_EQ(f.at(0.5 * L), -F_e);
  EXPECT_NEAR(f.at(0.25 * L), 0.0, 3e-17);
  EXPECT_NEAR(f.at(0.75 * L), 0.0, 1e-16);
  Rng rng(3);
  for (int k = 0; k < 10000; ++k) {
    const double x = -2.0 * L + 5.0 * L * rng.uniform();
    const double u = x * (1.0 / L);  // the argument at() forms
    ASSERT_NEAR(f.at(x), F_e * static_cast<double>(reference(u)), F_e * kTol) << "x = " << x;
    // Against the true cos(2 pi x / L): plus the rounding of x / L (a few ulp of |u| <= 3).
    const long double exact =
        std::cos(6.283185307179586476925286766559005768L * static_cast<long double>(x) / L);
    ASSERT_NEAR(f.at(x), F_e * static_cast<double>(exact), 5e-16) << "x = " << x;
    ASSERT_NEAR(f.at(x), f.at(x + L), 5e-16) << "x = " << x;
    ASSERT_EQ(f.at(x), f.at(-x)) << "x = " << x;
  }
  const CosineField off{0.0, 1.0 / L};
  EXPECT_EQ(off.at(3.0), 0.0);
  const CosineField other{-2.0, 1.0 / 7.0};  // sign and wavelength carried through
  EXPECT_NEAR(other.at(7.0 / 3.0), 1.0, 1e-15);
}

// The per-disk loop is compiled for AVX2 and for the baseline, picked at run time: whichever
// runs, it must give the bits of the scalar function, or runs on two machines would differ.
TEST(CosineField, VectorisedLoopGivesTheScalarBits) {
  Rng rng(11);
  const double L = 40.0, F_e = 0.0125;
  std::vector<double> x(1003), out(x.size());
  for (double& v : x) v = -L + 3.0 * L * rng.uniform();
  evaluate_field(x.data(), x.size(), F_e, 1.0 / L, out.data());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double scalar = F_e * cos_2pi(x[i] * (1.0 / L));
    ASSERT_EQ(std::memcmp(&out[i], &scalar, sizeof scalar), 0) << "x = " << x[i];
  }
}

}  // namespace
}  // namespace wetsim
