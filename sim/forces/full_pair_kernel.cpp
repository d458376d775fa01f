#include "forces/full_pair_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "forces/full_pair_rows.h"
#include "forces/thread_parts.h"
#include "model/repulsion_law.h"

namespace wetsim {

namespace full_rows {

void book_change(const Rows& r, std::size_t i, std::uint32_t k, bool bridged, double s,
                 PairForceSums& sums, BridgeEvents* events) {
  r.flag[k] = bridged;
  if (k < r.upper_start[i]) return;  // the lower copy: its twin in row j books the event
  r.half_flag[r.half_slot[k]] = bridged;
  // As pair_forces(): the bridge potential F_c s vanishes at rupture and appears at formation.
  if (bridged) {
    ++sums.formed;
    sums.bridge_loss -= kCapillaryForce * s;
  } else {
    ++sums.ruptures;
    sums.bridge_loss += kCapillaryForce * s;
  }
  if (events != nullptr) {
    events->push_back({static_cast<std::int32_t>(i), r.partner[k], r.kind[k], !bridged, s});
  }
}

namespace {

// The lanes' sum in the AVX-512 build's order (full_pair_kernel.h).
double lane_tree(const double* a) {
  const double b0 = a[0] + a[4], b1 = a[1] + a[5], b2 = a[2] + a[6], b3 = a[3] + a[7];
  return (b0 + b2) + (b1 + b3);
}

// The scalar build: entry by entry, each into its lane's sum; the same operations as the
// AVX-512 build lane by lane, so the same bits.
template <class Law, bool kBridges>
void rows_scalar(const Rows& r, std::size_t begin, std::size_t end, PairForceSums& sums,
                 BridgeEvents* events) {
  const double L = r.L, half_L = r.half_L, s_c = r.s_c;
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
        const bool bridged = was_bridged ? !(s > s_c) : touching;
        if (bridged != was_bridged) book_change(r, i, k, bridged, s, sums, events);
        if (bridged) f = -kCapillaryForce;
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

void rows(PairKernelLanes lanes, double exponent, bool bridges, const Rows& r, std::size_t begin,
          std::size_t end, PairForceSums& sums, BridgeEvents* events) {
  if (lanes == PairKernelLanes::kAvx512) {
    rows_avx512(exponent, bridges, r, begin, end, sums, events);
  } else if (lanes == PairKernelLanes::kAvx2) {
    rows_avx2(exponent, bridges, r, begin, end, sums, events);
  } else {
    for_law_and_scene(exponent, bridges, [&]<class Law, bool kBridges>() {
      rows_scalar<Law, kBridges>(r, begin, end, sums, events);
    });
  }
}

}  // namespace
}  // namespace full_rows

PairKernelLanes pair_kernel_lanes() {
  static const PairKernelLanes lanes = [] {
    PairKernelLanes best = PairKernelLanes::kScalar;
    for (PairKernelLanes l : {PairKernelLanes::kAvx512, PairKernelLanes::kAvx2}) {
      if (cpu_has_lanes(l)) {
        best = l;
        break;
      }
    }
    const char* forced = std::getenv("WETSIM_PAIR_LANES");
    if (forced == nullptr || *forced == '\0') return best;
    // Only narrower: the lanes named, where they are narrower than the CPU's widest.
    if (std::strcmp(forced, "scalar") == 0) return PairKernelLanes::kScalar;
    if (std::strcmp(forced, "avx2") == 0) {
      return best == PairKernelLanes::kAvx512 ? PairKernelLanes::kAvx2 : best;
    }
    throw std::runtime_error(std::string("WETSIM_PAIR_LANES: unknown value \"") + forced +
                             "\" (allowed: avx2, scalar; unset for the CPU's widest lanes)");
  }();
  return lanes;
}

bool cpu_has_lanes(PairKernelLanes lanes) {
  __builtin_cpu_init();
  switch (lanes) {
    case PairKernelLanes::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512dq");
    case PairKernelLanes::kAvx2:
      return __builtin_cpu_supports("avx2");
    case PairKernelLanes::kScalar:
      return true;
  }
  return false;
}

const char* lanes_name(PairKernelLanes lanes) {
  switch (lanes) {
    case PairKernelLanes::kAvx512:
      return "avx512";
    case PairKernelLanes::kAvx2:
      return "avx2";
    case PairKernelLanes::kScalar:
      return "scalar";
  }
  return "?";
}

PairForceSums full_pair_forces(double exponent, const std::vector<double>& x,
                               const std::vector<double>& y, std::vector<double>& fx,
                               std::vector<double>& fy, FullNeighbourList& full,
                               NeighbourList& half, const Box& box, const DiskSpecies& sp,
                               const CapillaryBridge& bridge, const PairForceOptions& opt,
                               PairKernelLanes lanes) {
  if (!has_repulsion_law(exponent)) {
    throw std::invalid_argument("repulsion exponent must be 0.5 or 1.5");
  }
  if (!cpu_has_lanes(lanes)) {
    throw std::invalid_argument(std::string("full_pair_forces: this CPU has no ") +
                                lanes_name(lanes) + " lanes");
  }
  if (opt.energy || !opt.commit) {
    throw std::invalid_argument("full_pair_forces: energy and read-only passes use pair_forces()");
  }
  full.sync(half);
  full_rows::Rows r{};
  r.x = x.data();
  r.y = y.data();
  r.fx = fx.data();
  r.fy = fy.data();
  r.row_start = full.row_start();
  r.row_end = full.row_end();
  r.upper_start = full.upper_start();
  r.half_slot = full.half_slot();
  r.partner = full.partner();
  r.kind = full.kind();
  r.flag = full.bridge();
  r.half_flag = half.bridge_keeping_generation();
  r.L = box.L();
  r.half_L = 0.5 * box.L();
  r.s_c = bridge.s_c;
  for (int k = 0; k < full_rows::kLanes; ++k) {  // kinds beyond 2 are never indexed
    const PairConstants& pc = sp.pair_by_index(std::min(k, 2));
    r.sigma[k] = opt.radius_scale * pc.sigma;
    r.inv_sigma[k] = 1.0 / r.sigma[k];
    r.sigma2[k] = r.sigma[k] * r.sigma[k];
    r.C[k] = pc.C_ij;
  }
  const std::size_t n = x.size();
  const int parts = std::max(opt.threads, 1);
  // Rows are independent: each part writes its own disks' forces. Only the sums and the
  // events are per part, joined in part order (parts are contiguous rows: row order).
  std::vector<PairForceSums> part_sums(parts);
  static thread_local std::vector<BridgeEvents> scratch_events;
  auto& part_events = scratch_events;
  part_events.resize(parts);
  for (auto& e : part_events) e.clear();
  BridgeEvents* events = opt.events;
  for_parts(n, parts, [&](int p, std::size_t b, std::size_t e) {
    full_rows::rows(lanes, exponent, opt.bridges, r, b, e, part_sums[p],
                    events != nullptr ? (parts == 1 ? events : &part_events[p]) : nullptr);
  });
  PairForceSums sums;
  for (int p = 0; p < parts; ++p) {
    const PairForceSums& ps = part_sums[p];
    sums.ruptures += ps.ruptures;
    sums.formed += ps.formed;
    sums.max_overlap = std::max(sums.max_overlap, ps.max_overlap);
    sums.bridge_loss += ps.bridge_loss;
    if (events != nullptr && parts > 1) {
      events->insert(events->end(), part_events[p].begin(), part_events[p].end());
    }
  }
  return sums;
}

}  // namespace wetsim
