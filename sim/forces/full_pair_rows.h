// What the scalar, AVX2 and AVX-512 builds of the full-list kernel share (full_pair_kernel.h):
// the rows' inputs as raw pointers, the species tables indexed by pair kind, the booking of a
// bridge decision that changed, and the kernel around a build of the rows. The rows themselves
// are templates over the repulsion and bridge laws (full_pair_rows_scalar.h, _avx2.h,
// _avx512.h), so that a test can build them with a law of its own. Internal to forces/ and its
// tests.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "forces/bridge_event.h"
#include "forces/pair_forces.h"
#include "model/repulsion_law.h"
#include "neighbours/full_list.h"

namespace wetsim::full_rows {

inline constexpr int kLanes = 8;

struct Rows {
  const double *x, *y;
  double *fx, *fy;
  const std::uint32_t *row_start, *row_end, *upper_start, *half_slot;  // full_list.h
  const std::int32_t* partner;
  const std::uint8_t* kind;
  std::uint8_t* flag;       // the full list's flags (both copies of each pair)
  std::uint8_t* half_flag;  // the half list's, written by the upper copy
  double L, half_L, s_c;
  // Per pair kind (0 ss, 1 sl, 2 ll), padded to a lane group for a permute.
  alignas(64) double sigma[kLanes], inv_sigma[kLanes], sigma2[kLanes], C[kLanes];
};

// Row i's entry k changed its bridge to `bridged` at surface separation s, where the bridge's
// potential is u (the law's, computed by the caller on its lanes): both flags, and from the
// upper copy (j > i) the count, the energy booked and the event, in row order.
void book_change(const Rows& r, std::size_t i, std::uint32_t k, bool bridged, double s, double u,
                 PairForceSums& sums, BridgeEvents* events);

// One build of the rows for one law and scene: rows [begin, end) into r.fx, r.fy.
using RowsFunction = void (*)(const Rows& r, std::size_t begin, std::size_t end,
                              PairForceSums& sums, BridgeEvents* events);

// full_pair_forces() around a build of the rows (its checks, the list synced, the rows split
// over threads, the parts' sums and events joined in row order).
PairForceSums run_rows(RowsFunction rows, const std::vector<double>& x,
                       const std::vector<double>& y, std::vector<double>& fx,
                       std::vector<double>& fy, FullNeighbourList& full, NeighbourList& half,
                       const Box& box, const DiskSpecies& sp, const CapillaryBridge& bridge,
                       const PairForceOptions& opt);

// Calls f.template operator()<Law, kBridges>() for the run's law (exponent 0.5 or 1.5) and scene,
// the one dispatch of the three builds (each with BridgeLaw). Safe in the SIMD files: there `f`
// is a lambda of their own, so this instantiation is internal to them, never a copy the linker
// could share.
template <class F>
void for_law_and_scene(double exponent, bool bridges, F&& f) {
  with_repulsion_law(exponent, [&]<class Law>() {
    bridges ? f.template operator()<Law, true>() : f.template operator()<Law, false>();
  });
}

// The builds of the rows a run uses (the run's repulsion law, BridgeLaw, its scene):
// full_pair_kernel.cpp, full_pair_rows_avx2.cpp, full_pair_rows_avx512.cpp. Call a SIMD build
// only where the CPU has it; nullptr for an exponent no law is compiled for.
RowsFunction rows_scalar_for(double exponent, bool bridges);
RowsFunction rows_avx2_for(double exponent, bool bridges);
RowsFunction rows_avx512_for(double exponent, bool bridges);

}  // namespace wetsim::full_rows
