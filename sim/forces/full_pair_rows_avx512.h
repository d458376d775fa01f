// The AVX-512 build of the full-list kernel's rows (full_pair_kernel.h), a template over the
// repulsion and bridge laws: one row's entries eight at a time as the lanes of a register.
// Include it only from a file compiled for AVX-512 (full_pair_rows_avx512.cpp, see
// sim/CMakeLists.txt; a test building it with its own law): everything here is internal to
// that file and calls only intrinsics, internal functions and book_change() (compiled for the
// baseline), since an inline function of a shared header instantiated here would be AVX-512
// code the linker might keep for the whole program. Every operation is the scalar
// build's, lane by lane: no fused multiply-add (-ffp-contract=off), IEEE square root and
// division, masked lanes left exactly as they were.
#pragma once

#include <immintrin.h>

#include "forces/full_pair_rows.h"

namespace wetsim::full_rows {
namespace {  // internal to each file that includes this one, built with its flags

// A lane group for the laws' templates (Law::force, Bridge::pull, ... work on it as on a
// double); a comparison gives the lanes' mask.
struct Lanes {
  __m512d v;
  Lanes(__m512d a) : v(a) {}                          // a register as a lane group
  explicit Lanes(double a) : v(_mm512_set1_pd(a)) {}  // a broadcast
};
inline Lanes operator+(Lanes a, Lanes b) { return {_mm512_add_pd(a.v, b.v)}; }
inline Lanes operator-(Lanes a, Lanes b) { return {_mm512_sub_pd(a.v, b.v)}; }
inline Lanes operator*(Lanes a, Lanes b) { return {_mm512_mul_pd(a.v, b.v)}; }
inline Lanes operator/(Lanes a, Lanes b) { return {_mm512_div_pd(a.v, b.v)}; }
inline __mmask8 operator>(Lanes a, Lanes b) { return _mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ); }
inline Lanes sqrt(Lanes a) { return {_mm512_sqrt_pd(a.v)}; }

inline double lane_tree(__m512d a) {  // ((0+4) + (2+6)) + ((1+5) + (3+7)), as the scalar build
  const __m256d b = _mm256_add_pd(_mm512_castpd512_pd256(a), _mm512_extractf64x4_pd(a, 1));
  const __m128d c = _mm_add_pd(_mm256_castpd256_pd128(b), _mm256_extractf128_pd(b, 1));
  return _mm_cvtsd_f64(_mm_add_sd(c, _mm_unpackhi_pd(c, c)));
}

inline __m512d min_image(__m512d d, __m512d L, __m512d neg_L, __m512d half_L, __m512d neg_half_L) {
  d = _mm512_mask_sub_pd(d, _mm512_cmp_pd_mask(d, half_L, _CMP_GT_OQ), d, L);
  return _mm512_mask_sub_pd(d, _mm512_cmp_pd_mask(d, neg_half_L, _CMP_LT_OQ), d, neg_L);
}

template <class Law, class Bridge, bool kBridges>
void rows_avx512(const Rows& r, std::size_t begin, std::size_t end, PairForceSums& sums,
          BridgeEvents* events) {
  const __m512d L = _mm512_set1_pd(r.L), neg_L = _mm512_set1_pd(-r.L);
  const __m512d half_L = _mm512_set1_pd(r.half_L), neg_half_L = _mm512_set1_pd(-r.half_L);
  const __m512d s_c = _mm512_set1_pd(r.s_c), zero = _mm512_setzero_pd();
  const Lanes s_rupture = Bridge::rupture_distance(Lanes{s_c});
  const __m512d neg_zero = _mm512_set1_pd(-0.0);
  const __m512d t_sigma = _mm512_load_pd(r.sigma), t_inv_sigma = _mm512_load_pd(r.inv_sigma);
  const __m512d t_sigma2 = _mm512_load_pd(r.sigma2), t_C = _mm512_load_pd(r.C);
  __m512d max_overlap = _mm512_set1_pd(sums.max_overlap);
  alignas(64) double s_lane[kLanes], u_lane[kLanes];
  // Locals: the stores into fx, fy might alias the Rows object, which would make the compiler
  // reload every pointer from it after each row.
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
    const __m512d xi = _mm512_set1_pd(x[i]), yi = _mm512_set1_pd(y[i]);
    __m512d ax = zero, ay = zero;
    const std::uint32_t row_end = row_ends[i];
    for (std::uint32_t base = row_start[i]; base < row_end; base += kLanes) {
      const std::uint32_t left = row_end - base;
      const __mmask8 valid = left >= kLanes ? 0xFF : static_cast<__mmask8>((1u << left) - 1);
      const __m256i j = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(partner + base));
      const __m512d xj = _mm512_mask_i32gather_pd(zero, valid, j, x, 8);
      const __m512d yj = _mm512_mask_i32gather_pd(zero, valid, j, y, 8);
      const __m512d dx = min_image(_mm512_sub_pd(xj, xi), L, neg_L, half_L, neg_half_L);
      const __m512d dy = min_image(_mm512_sub_pd(yj, yi), L, neg_L, half_L, neg_half_L);
      const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
      const __m512i kk =
          _mm512_cvtepu8_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(kind + base)));
      const __mmask8 touching =
          _mm512_mask_cmp_pd_mask(valid, r2, _mm512_permutexvar_pd(kk, t_sigma2), _CMP_LE_OQ);
      __mmask8 was_bridged = 0;
      if (kBridges) {
        const __m128i f = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(flag + base));
        was_bridged = static_cast<__mmask8>(_mm_test_epi8_mask(f, f)) & valid;
      }
      const __mmask8 active = touching | was_bridged;
      if (active == 0) continue;  // the common case: no lane touches or holds a bridge
      const __m512d dist = _mm512_sqrt_pd(r2);
      const __m512d s = _mm512_sub_pd(dist, _mm512_permutexvar_pd(kk, t_sigma));
      __m512d f = zero;
      if (kBridges) {
        const __mmask8 stretched = stretched_past(Lanes{s}, s_rupture);
        const __mmask8 bridged =
            static_cast<__mmask8>((was_bridged & ~stretched) | (~was_bridged & touching));
        const __mmask8 changed = static_cast<__mmask8>((bridged ^ was_bridged) & active);
        if (changed != 0) {  // rare: book in lane order, which is row order
          _mm512_store_pd(s_lane, s);
          _mm512_store_pd(u_lane, Bridge::potential(Lanes{s}, Lanes{s_c}).v);
          for (unsigned m = changed; m != 0; m &= m - 1) {
            const int lane = __builtin_ctz(m);
            book_change(r, i, base + lane, (bridged >> lane) & 1, s_lane[lane], u_lane[lane], sums,
                        events);
          }
        }
        const __m512d pull = Bridge::pull(Lanes{s}, Lanes{s_c}).v;
        // 0 - pull, as the half loop's f -= pull: a plain subtraction, which the compiler folds
        // for a constant pull.
        f = _mm512_mask_mov_pd(f, bridged, _mm512_sub_pd(zero, pull));
      }
      const __m512d delta = _mm512_xor_pd(s, neg_zero);  // -s, exactly
      const __mmask8 overlapping = _mm512_mask_cmp_pd_mask(active, delta, zero, _CMP_GT_OQ);
      if (overlapping != 0) {  // a group of stretched bridges alone needs no second root
        const Lanes force = Law::force(Lanes{_mm512_permutexvar_pd(kk, t_C)}, Lanes{delta});
        f = _mm512_mask_add_pd(f, overlapping, f, force.v);
        max_overlap =
            _mm512_mask_max_pd(max_overlap, overlapping, max_overlap,
                               _mm512_mul_pd(delta, _mm512_permutexvar_pd(kk, t_inv_sigma)));
      }
      const __mmask8 pushes = _mm512_mask_cmp_pd_mask(active, f, zero, _CMP_NEQ_UQ);
      const __m512d fr = _mm512_div_pd(f, dist);
      ax = _mm512_mask_sub_pd(ax, pushes, ax, _mm512_mul_pd(fr, dx));
      ay = _mm512_mask_sub_pd(ay, pushes, ay, _mm512_mul_pd(fr, dy));
    }
    fx[i] = lane_tree(ax);
    fy[i] = lane_tree(ay);
  }
  // The lanes' largest by hand: _mm512_reduce_max_pd draws a false "used uninitialized" from
  // GCC 12's own header once inlined here. The values are >= 0, so the order is immaterial.
  alignas(64) double m[kLanes];
  _mm512_store_pd(m, max_overlap);
  double out = m[0];
  for (int k = 1; k < kLanes; ++k) out = m[k] > out ? m[k] : out;
  sums.max_overlap = out;
}

}  // namespace
}  // namespace wetsim::full_rows
