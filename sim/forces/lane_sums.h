// Sums and maxima over per-disk arrays with four independent accumulators: a single
// accumulator chains every addition on the previous one (latency bound) and strict IEEE
// arithmetic forbids the compiler from splitting it. The order is fixed, so results are
// reproducible bit for bit.
#pragma once

#include <cstddef>

namespace wetsim {

inline double sum4(const double* a, std::size_t n) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i];
    s1 += a[i + 1];
    s2 += a[i + 2];
    s3 += a[i + 3];
  }
  for (; i < n; ++i) s0 += a[i];
  return (s0 + s1) + (s2 + s3);
}

// For the list's rebuild test: with d_i = (x[i] - rx[i], y[i] - ry[i]) and c their mean,
// max over i of |d_i - c|^2 (max2) and |c|^2 (mean2); restrict-qualified, with an AVX2 clone. For
// any c, |d_i - d_j| <= |d_i - c| + |d_j - c|, so max2 <= (skin/2)^2 keeps the list valid, and a
// uniform drift of the whole packing, which changes no pair distance, no longer forces a rebuild
// every step. Fixed-order sums: the same bits on every run.
struct RelativeDisplacement {
  double max2 = 0, mean2 = 0;
};
RelativeDisplacement max_relative_displacement2(const double* x, const double* y, const double* rx,
                                                const double* ry, std::size_t n);

}  // namespace wetsim
