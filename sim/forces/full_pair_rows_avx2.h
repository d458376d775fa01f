// The AVX2 build of the full-list kernel's rows (full_pair_kernel.h), for CPUs without AVX-512,
// a template over the repulsion and bridge laws: a row's entries four at a time. Group g of a
// row holds entries 4g..4g+3, which are lanes 0-3 (g even) or 4-7 (g odd) of the eight lane
// sums, so the sums, their order and the lane tree are the AVX-512 and scalar builds' and so
// are the bits. Include it only from a file compiled for AVX2 alone (full_pair_rows_avx2.cpp,
// see sim/CMakeLists.txt; a test building it with its own law), with the rules of
// full_pair_rows_avx512.h: only intrinsics, internal functions and book_change(); no fused
// multiply-add. Without mask registers a lane left out adds +0.0, which leaves every sum
// (-0.0 included) exactly as it was.
#pragma once

#include <immintrin.h>

#include <cstring>

#include "forces/full_pair_rows.h"

namespace wetsim::full_rows {
namespace {  // internal to each file that includes this one, built with its flags

// A lane group for the laws' templates (Law::force, Bridge::pull, ... work on it as on a
// double); a comparison gives the lanes' mask as a lane group (all ones or all zeros).
struct Lanes {
  __m256d v;
  Lanes(__m256d a) : v(a) {}                          // a register as a lane group
  explicit Lanes(double a) : v(_mm256_set1_pd(a)) {}  // a broadcast
};
inline Lanes operator+(Lanes a, Lanes b) { return {_mm256_add_pd(a.v, b.v)}; }
inline Lanes operator-(Lanes a, Lanes b) { return {_mm256_sub_pd(a.v, b.v)}; }
inline Lanes operator*(Lanes a, Lanes b) { return {_mm256_mul_pd(a.v, b.v)}; }
inline Lanes operator/(Lanes a, Lanes b) { return {_mm256_div_pd(a.v, b.v)}; }
inline Lanes operator>(Lanes a, Lanes b) { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
inline Lanes sqrt(Lanes a) { return {_mm256_sqrt_pd(a.v)}; }

inline double lane_tree(__m256d lo, __m256d hi) {  // ((0+4) + (2+6)) + ((1+5) + (3+7))
  const __m256d b = _mm256_add_pd(lo, hi);
  const __m128d c = _mm_add_pd(_mm256_castpd256_pd128(b), _mm256_extractf128_pd(b, 1));
  return _mm_cvtsd_f64(_mm_add_sd(c, _mm_unpackhi_pd(c, c)));
}

inline __m256d min_image(__m256d d, __m256d L, __m256d neg_L, __m256d half_L, __m256d neg_half_L) {
  d = _mm256_sub_pd(d, _mm256_and_pd(_mm256_cmp_pd(d, half_L, _CMP_GT_OQ), L));
  return _mm256_sub_pd(d, _mm256_and_pd(_mm256_cmp_pd(d, neg_half_L, _CMP_LT_OQ), neg_L));
}

// Four bytes at p as 64-bit lanes.
inline __m256i bytes_as_lanes(const std::uint8_t* p) {
  std::int32_t four;
  std::memcpy(&four, p, sizeof four);
  return _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(four));
}

struct KindTable {  // a per-kind constant as lanes, chosen by two blends
  __m256d k0, k1, k2;
  explicit KindTable(const double* t)
      : k0(_mm256_set1_pd(t[0])), k1(_mm256_set1_pd(t[1])), k2(_mm256_set1_pd(t[2])) {}
  __m256d operator()(__m256d is1, __m256d is2) const {
    return _mm256_blendv_pd(_mm256_blendv_pd(k0, k1, is1), k2, is2);
  }
};

template <class Law, class Bridge, bool kBridges>
void rows_avx2(const Rows& r, std::size_t begin, std::size_t end, PairForceSums& sums,
          BridgeEvents* events) {
  const __m256d L = _mm256_set1_pd(r.L), neg_L = _mm256_set1_pd(-r.L);
  const __m256d half_L = _mm256_set1_pd(r.half_L), neg_half_L = _mm256_set1_pd(-r.half_L);
  const __m256d s_c = _mm256_set1_pd(r.s_c), zero = _mm256_setzero_pd();
  const Lanes s_rupture = Bridge::rupture_distance(Lanes{s_c});
  const __m256d neg_zero = _mm256_set1_pd(-0.0);
  const __m256i one = _mm256_set1_epi64x(1), two = _mm256_set1_epi64x(2);
  const __m256i lane_index = _mm256_setr_epi64x(0, 1, 2, 3);
  const KindTable t_sigma(r.sigma), t_inv_sigma(r.inv_sigma), t_sigma2(r.sigma2), t_C(r.C);
  __m256d max_overlap = _mm256_set1_pd(sums.max_overlap);
  alignas(32) double s_lane[4], u_lane[4];
  const double* x = r.x;
  const double* y = r.y;
  double* fx = r.fx;
  double* fy = r.fy;
  const std::uint32_t* row_start = r.row_start;
  const std::uint32_t* row_ends = r.row_end;
  const std::int32_t* partner = r.partner;
  const std::uint8_t* kind = r.kind;
  const std::uint8_t* flag = r.flag;
  for (std::size_t i = begin; i < end; ++i) {
    const __m256d xi = _mm256_set1_pd(x[i]), yi = _mm256_set1_pd(y[i]);
    const std::uint32_t row_end = row_ends[i];
    // One group of four entries from `base` into the lane sums (acc_x, acc_y).
    auto group = [&](std::uint32_t base, __m256d& acc_x, __m256d& acc_y) {
      const __m256i left = _mm256_set1_epi64x(static_cast<long long>(row_end - base));
      const __m256d valid = _mm256_castsi256_pd(_mm256_cmpgt_epi64(left, lane_index));
      const __m128i j = _mm_loadu_si128(reinterpret_cast<const __m128i*>(partner + base));
      const __m256d xj = _mm256_mask_i32gather_pd(zero, x, j, valid, 8);
      const __m256d yj = _mm256_mask_i32gather_pd(zero, y, j, valid, 8);
      const __m256d dx = min_image(_mm256_sub_pd(xj, xi), L, neg_L, half_L, neg_half_L);
      const __m256d dy = min_image(_mm256_sub_pd(yj, yi), L, neg_L, half_L, neg_half_L);
      const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
      const __m256i kk = bytes_as_lanes(kind + base);
      const __m256d is1 = _mm256_castsi256_pd(_mm256_cmpeq_epi64(kk, one));
      const __m256d is2 = _mm256_castsi256_pd(_mm256_cmpeq_epi64(kk, two));
      const __m256d touching =
          _mm256_and_pd(valid, _mm256_cmp_pd(r2, t_sigma2(is1, is2), _CMP_LE_OQ));
      __m256d was_bridged = zero;
      if (kBridges) {
        const __m256i f = bytes_as_lanes(flag + base);
        was_bridged = _mm256_and_pd(
            valid, _mm256_castsi256_pd(_mm256_cmpgt_epi64(f, _mm256_setzero_si256())));
      }
      const __m256d active = _mm256_or_pd(touching, was_bridged);
      if (_mm256_movemask_pd(active) == 0) return;  // the common case
      const __m256d dist = _mm256_sqrt_pd(r2);
      const __m256d s = _mm256_sub_pd(dist, t_sigma(is1, is2));
      __m256d f = zero;
      if (kBridges) {
        const __m256d stretched = stretched_past(Lanes{s}, s_rupture).v;
        const __m256d bridged = _mm256_or_pd(_mm256_andnot_pd(stretched, was_bridged),
                                             _mm256_andnot_pd(was_bridged, touching));
        const int changed =
            _mm256_movemask_pd(_mm256_and_pd(_mm256_xor_pd(bridged, was_bridged), active));
        if (changed != 0) {  // rare: book in lane order, which is row order
          const int now = _mm256_movemask_pd(bridged);
          _mm256_store_pd(s_lane, s);
          _mm256_store_pd(u_lane, Bridge::potential(Lanes{s}, Lanes{s_c}).v);
          for (unsigned m = static_cast<unsigned>(changed); m != 0; m &= m - 1) {
            const int lane = __builtin_ctz(m);
            book_change(r, i, base + lane, (now >> lane) & 1, s_lane[lane], u_lane[lane], sums,
                        events);
          }
        }
        const __m256d pull = Bridge::pull(Lanes{s}, Lanes{s_c}).v;
        // 0 - pull, as the half loop's f -= pull: a plain subtraction, which the compiler folds
        // for a constant pull.
        f = _mm256_and_pd(bridged, _mm256_sub_pd(zero, pull));
      }
      const __m256d delta = _mm256_xor_pd(s, neg_zero);  // -s, exactly
      const __m256d overlapping = _mm256_and_pd(active, _mm256_cmp_pd(delta, zero, _CMP_GT_OQ));
      if (_mm256_movemask_pd(overlapping) != 0) {
        const Lanes force = Law::force(Lanes{t_C(is1, is2)}, Lanes{delta});
        f = _mm256_add_pd(f, _mm256_and_pd(overlapping, force.v));
        max_overlap = _mm256_max_pd(
            max_overlap, _mm256_and_pd(overlapping, _mm256_mul_pd(delta, t_inv_sigma(is1, is2))));
      }
      const __m256d pushes = _mm256_and_pd(active, _mm256_cmp_pd(f, zero, _CMP_NEQ_UQ));
      const __m256d fr = _mm256_div_pd(f, dist);
      acc_x = _mm256_sub_pd(acc_x, _mm256_and_pd(pushes, _mm256_mul_pd(fr, dx)));
      acc_y = _mm256_sub_pd(acc_y, _mm256_and_pd(pushes, _mm256_mul_pd(fr, dy)));
    };
    __m256d lo_x = zero, lo_y = zero, hi_x = zero, hi_y = zero;  // lanes 0-3 and 4-7
    for (std::uint32_t base = row_start[i]; base < row_end; base += 8) {
      group(base, lo_x, lo_y);
      if (base + 4 < row_end) group(base + 4, hi_x, hi_y);
    }
    fx[i] = lane_tree(lo_x, hi_x);
    fy[i] = lane_tree(lo_y, hi_y);
  }
  alignas(32) double m[4];
  _mm256_store_pd(m, max_overlap);
  double out = m[0];
  for (int k = 1; k < 4; ++k) out = m[k] > out ? m[k] : out;
  sums.max_overlap = out;
}

}  // namespace
}  // namespace wetsim::full_rows
