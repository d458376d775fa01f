// The shearing body force, Eq. (3): F_ex = e_y F_e cos(2 pi x / L), wavelength lambda = L.
// cos is evaluated by a polynomial that the compiler can inline and vectorise in the
// per-disk loops: it agrees with std::cos to about one ulp (tested), and it is the same
// arithmetic on every call, so runs stay reproducible bit for bit.
#pragma once

#include <cmath>
#include <cstddef>

namespace wetsim {

// cos(2 pi u) for |u| < 2^50. Written without library calls or branches so that the
// per-disk loops vectorise: with w = |u - round(u)| in [0, 1/2] and v = 1/4 - w in
// [-1/4, 1/4], cos(2 pi u) = cos(2 pi w) = sin(2 pi v), and sin on [-pi/2, pi/2] is its
// odd Taylor series to theta^21 (remainder below 2e-18).
inline double cos_2pi(double u) {
  // Round to nearest by adding and removing 1.5 * 2^52 (exact in IEEE double arithmetic,
  // which this project never relaxes: no -ffast-math).
  constexpr double kRound = 6755399441055744.0;
  const double w = std::fabs(u - ((u + kRound) - kRound));
  const double t = 6.283185307179586476925286766559 * (0.25 - w);
  const double t2 = t * t;
  double p = -1.0 / 51090942171709440000.0;  // -1/21!
  p = p * t2 + 1.0 / 121645100408832000.0;   // 1/19!
  p = p * t2 - 1.0 / 355687428096000.0;      // -1/17!
  p = p * t2 + 1.0 / 1307674368000.0;        // 1/15!
  p = p * t2 - 1.0 / 6227020800.0;           // -1/13!
  p = p * t2 + 1.0 / 39916800.0;             // 1/11!
  p = p * t2 - 1.0 / 362880.0;               // -1/9!
  p = p * t2 + 1.0 / 5040.0;                 // 1/7!
  p = p * t2 - 1.0 / 120.0;                  // -1/5!
  p = p * t2 + 1.0 / 6.0;                    // 1/3!
  p = p * t2 - 1.0;
  return -t * p;
}

// out[i] = amplitude * cos_2pi(x[i] * inv_L) for i < n. Compiled twice (AVX2 and baseline,
// chosen at run time); without FMA contraction (ISO C++ mode) both give the same bits.
void evaluate_field(const double* x, std::size_t n, double amplitude, double inv_L, double* out);

struct CosineField {
  double amplitude = 0;  // F_e
  double inv_L = 1;
  double at(double x) const { return amplitude * cos_2pi(x * inv_L); }
};

}  // namespace wetsim
