// The AVX-512 loops of `wetsim bench floor` (arithmetic_floor.h). Compiled for AVX-512 alone
// (sim/CMakeLists.txt), called only where the CPU has it. The operations are the full kernel's
// (forces/full_pair_rows_avx512.cpp): gathers, IEEE square roots and division, no FMA.
#include <immintrin.h>

#include "tools/arithmetic_floor.h"

namespace wetsim::floor_kernels {
namespace {

double total(__m512d a) { return _mm512_reduce_add_pd(a); }

__m512d law(__m512d r2, __m512d sigma, __m512d C) {
  const __m512d r = _mm512_sqrt_pd(r2);
  const __m512d f = _mm512_mul_pd(C, _mm512_sqrt_pd(_mm512_sub_pd(sigma, r)));
  return _mm512_div_pd(f, r);
}

}  // namespace

double avx512_law(const double* r2, int groups, long reps) {
  const __m512d sigma = _mm512_set1_pd(kSigma), C = _mm512_set1_pd(kC);
  __m512d acc0 = _mm512_setzero_pd(), acc1 = acc0;
  for (long k = 0; k < reps; ++k) {
    for (int g = 0; g + 1 < groups; g += 2) {  // two accumulators: no add chain
      acc0 = _mm512_add_pd(acc0, law(_mm512_loadu_pd(r2 + 8 * g), sigma, C));
      acc1 = _mm512_add_pd(acc1, law(_mm512_loadu_pd(r2 + 8 * g + 8), sigma, C));
    }
  }
  return total(_mm512_add_pd(acc0, acc1));
}

double avx512_gathers(const int* partner, const double* x, const double* y, int groups, long reps) {
  __m512d acc0 = _mm512_setzero_pd(), acc1 = acc0;
  const __m512d xi = _mm512_set1_pd(0.5);
  for (long k = 0; k < reps; ++k) {
    for (int g = 0; g < groups; ++g) {
      const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(partner + 8 * g));
      const __m512d xj = _mm512_mask_i32gather_pd(xi, 0xFF, j, x, 8);
      const __m512d yj = _mm512_mask_i32gather_pd(xi, 0xFF, j, y, 8);
      acc0 = _mm512_add_pd(acc0, _mm512_sub_pd(xj, xi));
      acc1 = _mm512_add_pd(acc1, _mm512_sub_pd(yj, xi));
    }
  }
  return total(_mm512_add_pd(acc0, acc1));
}

namespace {

// One group: gather its partners, the law, the force components into acc.
void gathered_group(const int* partner, const double* x, const double* y, __mmask8 lanes,
                    __m512d sigma, __m512d C, __m512d& acc_x, __m512d& acc_y) {
  const __m512d xi = _mm512_set1_pd(0.5), base = _mm512_set1_pd(0.8);
  const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(partner));
  const __m512d dx = _mm512_sub_pd(_mm512_mask_i32gather_pd(xi, lanes, j, x, 8), xi);
  const __m512d dy = _mm512_sub_pd(_mm512_mask_i32gather_pd(xi, lanes, j, y, 8), xi);
  // x, y within 0.05 of 0.5: r^2 = 0.8 + dx^2 + dy^2 stays in the law's range
  const __m512d r2 =
      _mm512_add_pd(base, _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)));
  const __m512d fr = law(r2, sigma, C);
  acc_x = _mm512_add_pd(acc_x, _mm512_mul_pd(fr, dx));
  acc_y = _mm512_add_pd(acc_y, _mm512_mul_pd(fr, dy));
}

}  // namespace

double avx512_gathers_and_law(const int* partner, const double* x, const double* y, int groups,
                              long reps, bool interleaved, int lanes) {
  const auto mask = static_cast<__mmask8>((1u << lanes) - 1);
  const __m512d sigma = _mm512_set1_pd(kSigma), C = _mm512_set1_pd(kC);
  __m512d ax0 = _mm512_setzero_pd(), ay0 = ax0, ax1 = ax0, ay1 = ax0;
  for (long k = 0; k < reps; ++k) {
    if (interleaved) {  // two rows' groups side by side, as a kernel could schedule them
      for (int g = 0; g + 1 < groups; g += 2) {
        gathered_group(partner + 8 * g, x, y, mask, sigma, C, ax0, ay0);
        gathered_group(partner + 8 * g + 8, x, y, mask, sigma, C, ax1, ay1);
      }
    } else {  // one group after another, as the full kernel's rows run (one group per row)
      for (int g = 0; g < groups; ++g) {
        gathered_group(partner + 8 * g, x, y, mask, sigma, C, ax0, ay0);
      }
    }
  }
  return total(_mm512_add_pd(_mm512_add_pd(ax0, ay0), _mm512_add_pd(ax1, ay1)));
}

}  // namespace wetsim::floor_kernels
