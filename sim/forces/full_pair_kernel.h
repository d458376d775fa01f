// The row-parallel pair kernel: the same forces as pair_forces() (pair_forces.h), evaluated over
// the full list (neighbours/full_list.h), where each row sums its own disk's force and nothing
// is scattered. Rows are independent, so a row's entries run as lanes of one SIMD register
// (AVX-512, eight doubles) and the rows split over threads with no per-thread force arrays.
//
// Bits: each row adds its entries' forces into eight lane sums (entry e into lane e % 8) and
// adds the lanes as ((0+4) + (2+6)) + ((1+5) + (3+7)). The AVX2 build (four lanes, groups
// alternating between lanes 0-3 and 4-7) and the scalar build do the same operations in the
// same order, so all three builds give the same bits, and one binary picks the widest the CPU
// has at run time (pair_kernel_lanes()). The bits are not
// those of pair_forces(), whose sums run in another order: which loop a run uses is part of its
// spec (numerics.pair_kernel). The forces of a row do not depend on numerics.threads.
#pragma once

#include <vector>

#include "forces/pair_forces.h"
#include "neighbours/full_list.h"

namespace wetsim {

enum class PairKernelLanes { kScalar, kAvx2, kAvx512 };

// The widest lanes this CPU runs: AVX-512 (F, BW, VL and DQ), else AVX2, else scalar; or the
// narrower build WETSIM_PAIR_LANES names ("avx2" or "scalar", to time or test it here; any
// other value throws std::runtime_error naming the variable).
PairKernelLanes pair_kernel_lanes();
bool cpu_has_lanes(PairKernelLanes lanes);
const char* lanes_name(PairKernelLanes lanes);

// Overwrites fx, fy. Bridge decisions are committed into both lists; `opt.energy` and
// `opt.commit == false` are not supported here (ForceField::measure() uses pair_forces()).
PairForceSums full_pair_forces(double exponent, const std::vector<double>& x,
                               const std::vector<double>& y, std::vector<double>& fx,
                               std::vector<double>& fy, FullNeighbourList& full,
                               NeighbourList& half, const Box& box, const DiskSpecies& sp,
                               const CapillaryBridge& bridge, const PairForceOptions& opt,
                               PairKernelLanes lanes = pair_kernel_lanes());

}  // namespace wetsim
