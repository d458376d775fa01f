#include "forces/pair_forces.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "forces/thread_parts.h"
#include "model/repulsion_law.h"

namespace wetsim {
namespace {

// Force (f > 0 repulsive) and bookkeeping for one pair at squared distance r2.
template <class Law, bool kBridges, bool kEnergy>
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
      const BridgeTransition t = bridge.next(bridged, touching, s);
      // The bridge potential F_c s vanishes at rupture (s just above s_c: ~eps lost) and
      // appears at formation (s <= 0: a tiny loss); both leave the mechanical energy.
      if (t == BridgeTransition::kRuptured) {
        ++sums.ruptures;
        sums.bridge_loss += kCapillaryForce * s;
      }
      if (t == BridgeTransition::kFormed) {
        ++sums.formed;
        sums.bridge_loss -= kCapillaryForce * s;
      }
      bridged = CapillaryBridge::exists_after(t);
      if (bridged) {
        f -= kCapillaryForce;
        if (kEnergy) sums.potential += kCapillaryForce * s;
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
template <class Law, bool kBridges, bool kCommit, bool kEnergy>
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
      const double f = PairEval<Law, kBridges, kEnergy>::eval(r2, sigma[kk], inv_sigma[kk], C[kk],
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
template <class Law, bool kBridges, bool kCommit, bool kEnergy>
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
    return loop_rows<Law, kBridges, kCommit, kEnergy>(0, n, x, y, fxv.data(), fyv.data(), list,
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
      part_sums[p] = loop_rows<Law, kBridges, kCommit, kEnergy>(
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

template <class Law>
PairForceSums dispatch_law(const std::vector<double>& x, const std::vector<double>& y,
                           std::vector<double>& fx, std::vector<double>& fy, NeighbourList& l,
                           const Box& b, const DiskSpecies& sp, const CapillaryBridge& br,
                           const PairForceOptions& o) {
  const double s = o.radius_scale;
  const int t = o.threads;
  BridgeEvents* ev = o.events;
  if (!o.bridges) {
    return o.energy ? loop<Law, false, false, true>(x, y, fx, fy, l, b, sp, br, s, t, ev)
                    : loop<Law, false, false, false>(x, y, fx, fy, l, b, sp, br, s, t, ev);
  }
  if (o.commit) {
    return o.energy ? loop<Law, true, true, true>(x, y, fx, fy, l, b, sp, br, s, t, ev)
                    : loop<Law, true, true, false>(x, y, fx, fy, l, b, sp, br, s, t, ev);
  }
  return o.energy ? loop<Law, true, false, true>(x, y, fx, fy, l, b, sp, br, s, t, ev)
                  : loop<Law, true, false, false>(x, y, fx, fy, l, b, sp, br, s, t, ev);
}

template <class Law, bool kBridges>
PairForceSums brute_force(const std::vector<double>& x, const std::vector<double>& y,
                          std::vector<double>& fx, std::vector<double>& fy,
                          const std::vector<std::uint8_t>& species,
                          const std::vector<std::pair<int, int>>& bridged_pairs, const Box& box,
                          const DiskSpecies& sp, const CapillaryBridge& bridge, double scale) {
  PairForceSums sums;
  const int n = static_cast<int>(x.size());
  fx.assign(n, 0.0);
  fy.assign(n, 0.0);
  std::vector<std::pair<int, int>> sorted = bridged_pairs;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = box.min_image(x[j] - x[i]);
      const double dy = box.min_image(y[j] - y[i]);
      const PairConstants& pc = sp.pair(species[i], species[j]);
      bool bridged = std::binary_search(sorted.begin(), sorted.end(), std::make_pair(i, j));
      double r = 0.0;
      const double sigma = scale * pc.sigma;
      const double f = PairEval<Law, kBridges, true>::eval(dx * dx + dy * dy, sigma, 1.0 / sigma,
                                                           pc.C_ij, bridged, bridge, sums, r);
      if (f == 0.0) continue;
      fx[i] -= f * dx / r;
      fy[i] -= f * dy / r;
      fx[j] += f * dx / r;
      fy[j] += f * dy / r;
    }
  }
  return sums;
}

}  // namespace

PairForceSums pair_forces(double exponent, const std::vector<double>& x,
                          const std::vector<double>& y, std::vector<double>& fx,
                          std::vector<double>& fy, NeighbourList& list, const Box& box,
                          const DiskSpecies& sp, const CapillaryBridge& bridge,
                          const PairForceOptions& opt) {
  PairForceSums sums;
  if (!with_repulsion_law(exponent, [&]<class Law>() {
        sums = dispatch_law<Law>(x, y, fx, fy, list, box, sp, bridge, opt);
      })) {
    throw std::invalid_argument("repulsion exponent must be 0.5 or 1.5");
  }
  return sums;
}

PairForceSums brute_force_pair_forces(
    double exponent, const std::vector<double>& x, const std::vector<double>& y,
    std::vector<double>& fx, std::vector<double>& fy, const std::vector<std::uint8_t>& species,
    const std::vector<std::pair<int, int>>& bridged, const Box& box, const DiskSpecies& sp,
    const CapillaryBridge& bridge, bool bridges, double radius_scale) {
  const auto& b = bridged;
  const double s = radius_scale;
  PairForceSums sums;
  if (!with_repulsion_law(exponent, [&]<class Law>() {
        sums = bridges ? brute_force<Law, true>(x, y, fx, fy, species, b, box, sp, bridge, s)
                       : brute_force<Law, false>(x, y, fx, fy, species, b, box, sp, bridge, s);
      })) {
    throw std::invalid_argument("repulsion exponent must be 0.5 or 1.5");
  }
  return sums;
}

}  // namespace wetsim
