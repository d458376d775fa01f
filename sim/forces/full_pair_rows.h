// What the scalar and the AVX-512 builds of the full-list kernel share (full_pair_kernel.h):
// the rows' inputs as raw pointers, the species tables indexed by pair kind, and the booking of
// a bridge decision that changed. Internal to forces/.
#pragma once

#include <cstddef>
#include <cstdint>

#include "forces/bridge_event.h"
#include "forces/pair_forces.h"
#include "model/repulsion_law.h"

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

// Row i's entry k changed its bridge to `bridged` at surface separation s: both flags, and from
// the upper copy (j > i) the count, the energy booked and the event, in row order.
void book_change(const Rows& r, std::size_t i, std::uint32_t k, bool bridged, double s,
                 PairForceSums& sums, BridgeEvents* events);

// Calls f.template operator()<Law, kBridges>() for the run's law (exponent 0.5 or 1.5) and scene,
// the one dispatch of the three builds. Safe in the SIMD files: there `f` is a lambda of their
// own, so this instantiation is internal to them, never a copy the linker could share.
template <class F>
void for_law_and_scene(double exponent, bool bridges, F&& f) {
  with_repulsion_law(exponent, [&]<class Law>() {
    bridges ? f.template operator()<Law, true>() : f.template operator()<Law, false>();
  });
}

// Rows [begin, end): the AVX-512 and AVX2 builds (full_pair_rows_avx512.cpp,
// full_pair_rows_avx2.cpp; call each only where the CPU has it). exponent 0.5 or 1.5.
void rows_avx512(double exponent, bool bridges, const Rows& r, std::size_t begin, std::size_t end,
                 PairForceSums& sums, BridgeEvents* events);
void rows_avx2(double exponent, bool bridges, const Rows& r, std::size_t begin, std::size_t end,
               PairForceSums& sums, BridgeEvents* events);

}  // namespace wetsim::full_rows
