#include "forces/full_pair_kernel.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "forces/full_pair_rows.h"
#include "forces/full_pair_rows_scalar.h"
#include "forces/thread_parts.h"
#include "model/bridge_law.h"
#include "model/repulsion_law.h"

namespace wetsim {

namespace full_rows {

void book_change(const Rows& r, std::size_t i, std::uint32_t k, bool bridged, double s, double u,
                 PairForceSums& sums, BridgeEvents* events) {
  r.flag[k] = bridged;
  if (k < r.upper_start[i]) return;  // the lower copy: its twin in row j books the event
  r.half_flag[r.half_slot[k]] = bridged;
  // As pair_forces(): the bridge's potential vanishes at rupture and appears at formation.
  if (bridged) {
    ++sums.formed;
    sums.bridge_loss -= u;
  } else {
    ++sums.ruptures;
    sums.bridge_loss += u;
  }
  if (events != nullptr) {
    events->push_back({static_cast<std::int32_t>(i), r.partner[k], r.kind[k], !bridged, s});
  }
}

RowsFunction rows_scalar_for(double exponent, bool bridges) {
  RowsFunction f = nullptr;
  for_law_and_scene(exponent, bridges,
                    [&]<class Law, bool kBridges>() { f = &rows_scalar<Law, BridgeLaw, kBridges>; });
  return f;
}

PairForceSums run_rows(RowsFunction rows, const std::vector<double>& x,
                       const std::vector<double>& y, std::vector<double>& fx,
                       std::vector<double>& fy, FullNeighbourList& full, NeighbourList& half,
                       const Box& box, const DiskSpecies& sp, const CapillaryBridge& bridge,
                       const PairForceOptions& opt) {
  if (rows == nullptr) throw std::invalid_argument("repulsion exponent must be 0.5 or 1.5");
  if (opt.energy || !opt.commit) {
    throw std::invalid_argument("full_pair_forces: energy and read-only passes use pair_forces()");
  }
  full.sync(half);
  Rows r{};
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
  for (int k = 0; k < kLanes; ++k) {  // kinds beyond 2 are never indexed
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
    rows(r, b, e, part_sums[p],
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
  if (!cpu_has_lanes(lanes)) {
    throw std::invalid_argument(std::string("full_pair_forces: this CPU has no ") +
                                lanes_name(lanes) + " lanes");
  }
  using namespace full_rows;
  const bool b = opt.bridges;
  const RowsFunction rows = lanes == PairKernelLanes::kAvx512 ? rows_avx512_for(exponent, b)
                            : lanes == PairKernelLanes::kAvx2 ? rows_avx2_for(exponent, b)
                                                              : rows_scalar_for(exponent, b);
  return full_rows::run_rows(rows, x, y, fx, fy, full, half, box, sp, bridge, opt);
}

}  // namespace wetsim
