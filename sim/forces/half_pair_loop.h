// The half loop of pair_forces() (pair_forces.h) as templates over the repulsion law
// (repulsion_law.h) and the bridge law (bridge_law.h), so that a law is written once and a test
// can instantiate the loop with a law of its own. Each pair once, Newton's third law applied
// by scattering into fx[j]; rows split over threads in parts summed in part order
// (thread_parts.h). Internal to forces/ and its tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "forces/pair_forces.h"
#include "forces/thread_parts.h"

namespace wetsim {
namespace half_loop {

// Force (f > 0 repulsive) and bookkeeping for one pair at squared distance r2.
template <class Law, class Bridge, bool kBridges, bool kEnergy>
struct PairEval {
  static inline double eval(double r2, double sigma, double inv_sigma, double C_ij, bool& bridged,
                            const CapillaryBridge& bridge, PairForceSums& sums, double& r_out) {
    const double sigma2 = sigma * sigma;
    const bool touching = r2 <= sigma2;
    if (!touching && !(kBridges && bridged)) return 0.0;  // the common case: nothing to do
    const double r = std::sqrt(r2);
    r_out = r;
    const double s = r - sigma;
    double f = 0.0;
    if (kBridges) {
      const BridgeTransition t = bridge.template next<Bridge>(bridged, touching, s);
      // The bridge's potential vanishes at rupture (s just above s_c: ~eps lost under the
      // constant pull) and appears at formation (s <= 0: a tiny loss); both leave the
      // mechanical energy.
      if (t == BridgeTransition::kRuptured) {
        ++sums.ruptures;
        sums.bridge_loss += Bridge::potential(s, bridge.s_c);
      }
      if (t == BridgeTransition::kFormed) {
        ++sums.formed;
        sums.bridge_loss -= Bridge::potential(s, bridge.s_c);
      }
      bridged = CapillaryBridge::exists_after(t);
      if (bridged) {
        f -= Bridge::pull(s, bridge.s_c);
        if (kEnergy) sums.potential += Bridge::potential(s, bridge.s_c);
      }
    }
    const double delta = -s;
    if (delta > 0.0) {  // r2 <= sigma2 with r rounding to sigma gives delta = 0: no force
      f += Law::force(C_ij, delta);
      sums.max_overlap = std::max(sums.max_overlap, delta * inv_sigma);
      if (kEnergy) sums.potential += Law::energy(C_ij, delta);
    }
    return f;
  }
};

// Rows [row_begin, row_end) of the list, adding into fx, fy (which the caller zeroed).
template <class Law, class Bridge, bool kBridges, bool kCommit, bool kEnergy>
PairForceSums loop_rows(std::size_t row_begin, std::size_t row_end, const double* x,
                        const double* y, double* fx, double* fy, const NeighbourList& list,
                        std::uint8_t* flag, const Box& box_in, const DiskSpecies& sp,
                        const CapillaryBridge& bridge_in, double scale, BridgeEvents* events) {
  // Local copies of everything the inner loop reads: through references, the compiler must
  // reload L, L/2, s_c and the sums from memory after every store into fx, fy and the flags
  // (they might alias). Same operations, so the same bits.
  const Box box = box_in;
  const CapillaryBridge bridge = bridge_in;
  PairForceSums sums;
  const std::uint32_t* start = list.row_start().data();
  const std::int32_t* partner = list.partner().data();
  const std::uint8_t* kind = list.kind().data();
  double sigma[3], inv_sigma[3], C[3];
  for (int k = 0; k < 3; ++k) {
    sigma[k] = scale * sp.pair_by_index(k).sigma;
    inv_sigma[k] = 1.0 / sigma[k];
    C[k] = sp.pair_by_index(k).C_ij;
  }
  for (std::size_t i = row_begin; i < row_end; ++i) {
    const double xi = x[i], yi = y[i];
    double fxi = 0.0, fyi = 0.0;
    for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::int32_t j = partner[k];
      const double dx = box.min_image(x[j] - xi);
      const double dy = box.min_image(y[j] - yi);
      const double r2 = dx * dx + dy * dy;
      bool bridged = kBridges && flag[k];
      double r = 0.0;
      const int kk = kind[k];
      const double f = PairEval<Law, Bridge, kBridges, kEnergy>::eval(r2, sigma[kk], inv_sigma[kk], C[kk],
                                                              bridged, bridge, sums, r);
      if (kBridges && kCommit) {
        if (events != nullptr && flag[k] != static_cast<std::uint8_t>(bridged)) {
          events->push_back({static_cast<std::int32_t>(i), j, static_cast<std::uint8_t>(kk),
                             !bridged, r - sigma[kk]});
        }
        flag[k] = bridged;
      }
      if (f == 0.0) continue;
      const double fr = f / r;
      const double fxp = fr * dx, fyp = fr * dy;
      fxi -= fxp;
      fyi -= fyp;
      fx[j] += fxp;
      fy[j] += fyp;
    }
    fx[i] += fxi;
    fy[i] += fyi;
  }
  PairForceSums out = sums;  // `sums` stays a local (no return-slot elision) while the loop runs
  return out;
}

// One part per thread: part p runs its rows into its own force arrays (part 0 into fx, fy),
// and the parts are added in part order, disk by disk. With one part this is the serial loop.
template <class Law, class Bridge, bool kBridges, bool kCommit, bool kEnergy>
PairForceSums loop(const std::vector<double>& xv, const std::vector<double>& yv,
                   std::vector<double>& fxv, std::vector<double>& fyv, NeighbourList& list,
                   const Box& box, const DiskSpecies& sp, const CapillaryBridge& bridge,
                   double scale, int parts, BridgeEvents* events) {
  const std::size_t n = xv.size();
  const double* x = xv.data();
  const double* y = yv.data();
  // The flags, taken once here and not by each part: write access counts as a change of the
  // list (NeighbourList::generation(), which the full list watches) and is not thread-safe.
  // Without commit they are only read, through the const view, which changes nothing.
  std::uint8_t* flag = kCommit ? list.bridge().data()
                               : const_cast<std::uint8_t*>(std::as_const(list).bridge().data());
  if (parts <= 1) {
    std::fill(fxv.begin(), fxv.end(), 0.0);
    std::fill(fyv.begin(), fyv.end(), 0.0);
    return loop_rows<Law, Bridge, kBridges, kCommit, kEnergy>(0, n, x, y, fxv.data(), fyv.data(), list,
                                                      flag, box, sp, bridge, scale, events);
  }
  // Scratch of the calling thread; bound to references here because inside the parallel
  // region the name of a thread_local would mean each worker's own (empty) copy.
  static thread_local std::vector<std::vector<double>> scratch_fx, scratch_fy;
  static thread_local std::vector<BridgeEvents> scratch_events;
  auto& extra_fx = scratch_fx;
  auto& extra_fy = scratch_fy;
  auto& part_events = scratch_events;
  part_events.resize(parts);
  for (auto& e : part_events) e.clear();
  extra_fx.resize(parts - 1);
  extra_fy.resize(parts - 1);
  for (auto& v : extra_fx) v.resize(n);
  for (auto& v : extra_fy) v.resize(n);
  std::vector<PairForceSums> part_sums(parts);
  double* fx0 = fxv.data();
  double* fy0 = fyv.data();
  // One parallel region (forking costs a few microseconds, a barrier less): the parts' rows,
  // then the sum of the parts' forces, disk by disk, in part order.
#pragma omp parallel num_threads(parts)
  {
#pragma omp for schedule(static, 1)
    for (int p = 0; p < parts; ++p) {
      double* fx = p == 0 ? fx0 : extra_fx[p - 1].data();
      double* fy = p == 0 ? fy0 : extra_fy[p - 1].data();
      std::fill(fx, fx + n, 0.0);
      std::fill(fy, fy + n, 0.0);
      const PartRange rows = part_range(n, parts, p);
      part_sums[p] = loop_rows<Law, Bridge, kBridges, kCommit, kEnergy>(
          rows.begin, rows.end, x, y, fx, fy, list, flag, box, sp, bridge, scale,
          events != nullptr ? &part_events[p] : nullptr);
    }
#pragma omp for schedule(static, 1)
    for (int p = 0; p < parts; ++p) {
      const PartRange disks = part_range(n, parts, p);
      for (int q = 0; q + 1 < parts; ++q) {
        const double* ex = extra_fx[q].data();
        const double* ey = extra_fy[q].data();
        for (std::size_t i = disks.begin; i < disks.end; ++i) {
          fx0[i] += ex[i];
          fy0[i] += ey[i];
        }
      }
    }
  }
  if (events != nullptr) {  // parts are contiguous rows: part order is row order
    for (const BridgeEvents& e : part_events) events->insert(events->end(), e.begin(), e.end());
  }
  PairForceSums sums;
  for (const PairForceSums& ps : part_sums) {
    sums.ruptures += ps.ruptures;
    sums.formed += ps.formed;
    sums.max_overlap = std::max(sums.max_overlap, ps.max_overlap);
    sums.potential += ps.potential;
    sums.bridge_loss += ps.bridge_loss;
  }
  return sums;
}

}  // namespace half_loop

// pair_forces() for one repulsion law and one bridge law.
template <class Law, class Bridge>
PairForceSums half_pair_forces(const std::vector<double>& x, const std::vector<double>& y,
                               std::vector<double>& fx, std::vector<double>& fy, NeighbourList& l,
                               const Box& b, const DiskSpecies& sp, const CapillaryBridge& br,
                               const PairForceOptions& o) {
  using half_loop::loop;
  const double s = o.radius_scale;
  const int t = o.threads;
  BridgeEvents* ev = o.events;
  if (!o.bridges) {
    return o.energy ? loop<Law, Bridge, false, false, true>(x, y, fx, fy, l, b, sp, br, s, t, ev)
                    : loop<Law, Bridge, false, false, false>(x, y, fx, fy, l, b, sp, br, s, t, ev);
  }
  if (o.commit) {
    return o.energy ? loop<Law, Bridge, true, true, true>(x, y, fx, fy, l, b, sp, br, s, t, ev)
                    : loop<Law, Bridge, true, true, false>(x, y, fx, fy, l, b, sp, br, s, t, ev);
  }
  return o.energy ? loop<Law, Bridge, true, false, true>(x, y, fx, fy, l, b, sp, br, s, t, ev)
                  : loop<Law, Bridge, true, false, false>(x, y, fx, fy, l, b, sp, br, s, t, ev);
}

}  // namespace wetsim
