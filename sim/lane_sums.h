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

// max over i of (x[i] - rx[i])^2 + (y[i] - ry[i])^2 (lane_sums.cpp: restrict-qualified, with
// an AVX2 clone; max is exact, so every clone and lane split gives the same value).
double max_displacement2(const double* x, const double* y, const double* rx, const double* ry,
                         std::size_t n);

}  // namespace wetsim
