// The pair loop, written once (minimum image, Newton's third law, bridge bookkeeping) and
// instantiated per force law and per scene (bridges on/off, commit or not, energy or not),
// so the inner loop carries no branch on the model (STYLE: HOOMD's evaluator pattern).
// Sign convention: f > 0 pushes i and j apart; the force on i is -f e_ij, e_ij = (r_j - r_i)/r.
#pragma once

#include <cstdint>
#include <vector>

#include "forces/bridge_event.h"
#include "model/box.h"
#include "model/capillary_bridge.h"
#include "model/disk_species.h"
#include "neighbours/neighbour_list.h"

namespace wetsim {

struct PairForceOptions {
  bool bridges = true;        // capillary bridges on (off in preparation / repulsion-only)
  bool commit = true;         // write the new bridge states into the list (once per step!)
  bool energy = false;        // also sum the potential energy
  double radius_scale = 1.0;  // < 1 while the disks inflate
  int threads = 1;            // parts the rows are split into (thread_parts.h)
  // With commit: each bridge formed or ruptured is appended here in row order (whatever
  // `threads`), for the integrator to place inside the step. nullptr: not recorded.
  BridgeEvents* events = nullptr;
};

struct PairForceSums {
  std::uint64_t ruptures = 0;
  std::uint64_t formed = 0;
  double max_overlap = 0;  // largest delta / (R_i + R_j)
  double potential = 0;    // repulsion + bridges (if energy was asked for)
  double bridge_loss = 0;  // mechanical energy removed by bridge events this evaluation
};

// Overwrites fx, fy with the pair forces.
PairForceSums pair_forces(double exponent, const std::vector<double>& x,
                          const std::vector<double>& y, std::vector<double>& fx,
                          std::vector<double>& fy, NeighbourList& list, const Box& box,
                          const DiskSpecies& sp, const CapillaryBridge& bridge,
                          const PairForceOptions& opt);

// The reference implementation the list-based loop is tested against: all pairs, O(N^2),
// bridges given as a set of memory-index pairs (i < j) and left unchanged.
PairForceSums brute_force_pair_forces(
    double exponent, const std::vector<double>& x, const std::vector<double>& y,
    std::vector<double>& fx, std::vector<double>& fy, const std::vector<std::uint8_t>& species,
    const std::vector<std::pair<int, int>>& bridged, const Box& box, const DiskSpecies& sp,
    const CapillaryBridge& bridge, bool bridges = true, double radius_scale = 1.0);

}  // namespace wetsim
