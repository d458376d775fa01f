// All forces of one step: keeps the neighbour list current (rebuild when a disk has moved
// more than half the skin, wrapping positions and carrying the bridges), runs the pair loop,
// and knows the scene (exponent, bridges, s_c). The field and drag are per-disk terms the
// integrators add in their own loops (cosine_field.h); Environment says which are on.
#pragma once

#include <cstdint>
#include <vector>

#include "forces/full_pair_kernel.h"
#include "forces/pair_forces.h"
#include "model/box.h"
#include "model/capillary_bridge.h"
#include "model/disk_species.h"
#include "model/model_constants.h"
#include "spec/run_spec.h"
#include "state/state.h"

namespace wetsim {

struct Environment {        // what the protocol switches on for a step
  double F_e = 0;           // field amplitude (Eq. 3)
  double drag = 0;          // b of Eq. (5); 0 = off
  double radius_scale = 1;  // inflation
  bool bridges = true;
};

class ForceField {
 public:
  ForceField(const ModelConstants& constants, const ModelParams& model,
             const NumericsParams& numerics);

  // Per-disk inverse masses in memory order; call after the disks are in place.
  void bind(const State& s);
  const double* inv_mass() const { return inv_mass_.data(); }

  // Pair forces into s.fx, s.fy at the current positions, committing bridge transitions
  // (and listing them in `events`, in row order, when given).
  PairForceSums compute(State& s, const Environment& env, BridgeEvents* events = nullptr);
  // Potential energy and largest overlap at the current positions; changes nothing.
  PairForceSums measure(const State& s, const Environment& env) const;

  // Wraps positions into the box and rebuilds the list (carrying bridges if asked).
  void rebuild(State& s, bool carry) const;
  // Sorts the disks in memory by cell (spatial_order.h) and rebuilds the list, keeping the
  // bridges by disk id. Called between steps, at times that depend only on the step count.
  void reorder(State& s);
  // Rebuilds the list from s.ref_x/ref_y exactly as it was (for a resumed run), then sets
  // the bridges from the table.
  void restore_list(State& s, const std::vector<IdPair>& bridges) const;

  const Box& box() const { return box_; }
  const DiskSpecies& species() const { return species_; }
  const CapillaryBridge& bridge() const { return bridge_; }
  double exponent() const { return exponent_; }
  bool capillary() const { return capillary_; }
  std::uint64_t rebuilds() const { return rebuilds_; }
  int threads() const { return threads_; }
  bool full_kernel() const { return full_kernel_; }
  // The full kernel's lanes (the best the CPU has, by default). Any choice gives the same bits;
  // for timing the scalar build beside the SIMD one (`wetsim bench --pair-kernel`).
  void set_lanes(PairKernelLanes lanes) { lanes_ = lanes; }
  PairKernelLanes lanes() const { return lanes_; }

 private:
  bool needs_rebuild(const State& s) const;

  Box box_;
  DiskSpecies species_;
  CapillaryBridge bridge_;
  double exponent_;
  bool capillary_;
  double half_skin2_;
  double quarter_box2_;
  bool check_;
  int threads_;
  bool full_kernel_;             // numerics.pair_kernel "full"
  FullNeighbourList full_list_;  // derived from s.pairs (full_list.h), for the full kernel
  PairKernelLanes lanes_ = pair_kernel_lanes();
  std::vector<double> inv_mass_;
  std::uint64_t rebuilds_ = 0;
  mutable std::vector<double> scratch_fx_, scratch_fy_;
};

}  // namespace wetsim
