// The scalar build of the full-list kernel's rows (full_pair_kernel.h), a template over the
// repulsion law and the bridge law: entry by entry, each into its lane's sum, the same
// operations as the AVX-512 build lane by lane, so the same bits. Internal to forces/ and its
// tests (which build it with a law of their own).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "forces/full_pair_rows.h"

namespace wetsim::full_rows {

// The lanes' sum in the AVX-512 build's order (full_pair_kernel.h).
inline double lane_tree(const double* a) {
  const double b0 = a[0] + a[4], b1 = a[1] + a[5], b2 = a[2] + a[6], b3 = a[3] + a[7];
  return (b0 + b2) + (b1 + b3);
}

template <class Law, class Bridge, bool kBridges>
void rows_scalar(const Rows& r, std::size_t begin, std::size_t end, PairForceSums& sums,
                 BridgeEvents* events) {
  const double L = r.L, half_L = r.half_L, s_c = r.s_c;
  const double s_rupture = Bridge::rupture_distance(s_c);
  double max_overlap = sums.max_overlap;
  for (std::size_t i = begin; i < end; ++i) {
    const double xi = r.x[i], yi = r.y[i];
    double ax[kLanes] = {}, ay[kLanes] = {};
    const std::uint32_t row_begin = r.row_start[i], row_end = r.row_end[i];
    for (std::uint32_t k = row_begin; k < row_end; ++k) {
      const std::int32_t j = r.partner[k];
      // Box::min_image, spelled out as the lanes do it.
      double dx = r.x[j] - xi;
      dx = dx - (dx > half_L ? L : 0.0);
      dx = dx - (dx < -half_L ? -L : 0.0);
      double dy = r.y[j] - yi;
      dy = dy - (dy > half_L ? L : 0.0);
      dy = dy - (dy < -half_L ? -L : 0.0);
      const double r2 = dx * dx + dy * dy;
      const int kk = r.kind[k];
      const bool touching = r2 <= r.sigma2[kk];
      const bool was_bridged = kBridges && r.flag[k];
      if (!touching && !was_bridged) continue;
      const double dist = std::sqrt(r2);
      const double s = dist - r.sigma[kk];
      double f = 0.0;
      if (kBridges) {
        const bool bridged = was_bridged ? !stretched_past(s, s_rupture) : touching;
        if (bridged != was_bridged) {
          book_change(r, i, k, bridged, s, Bridge::potential(s, s_c), sums, events);
        }
        if (bridged) f = 0.0 - Bridge::pull(s, s_c);  // as the half loop's f -= pull
      }
      const double delta = -s;
      if (delta > 0.0) {
        f = f + Law::force(r.C[kk], delta);
        max_overlap = std::max(max_overlap, delta * r.inv_sigma[kk]);
      }
      if (f == 0.0) continue;
      const double fr = f / dist;
      const int lane = static_cast<int>((k - row_begin) % kLanes);
      ax[lane] -= fr * dx;
      ay[lane] -= fr * dy;
    }
    r.fx[i] = lane_tree(ax);
    r.fy[i] = lane_tree(ay);
  }
  sums.max_overlap = max_overlap;
}

}  // namespace wetsim::full_rows
