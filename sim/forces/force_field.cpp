#include "forces/force_field.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "forces/lane_sums.h"
#include "state/spatial_order.h"

namespace wetsim {

ForceField::ForceField(const ModelConstants& constants, const ModelParams& model,
                       const NumericsParams& numerics)
    : box_(model.L),
      species_(constants.species),
      bridge_(constants.bridge),
      exponent_(model.exponent),
      capillary_(model.capillary),
      half_skin2_(0.25 * numerics.skin * numerics.skin),
      quarter_box2_(0.0625 * model.L * model.L),
      check_(numerics.check_neighbours),
      threads_(numerics.threads),
      full_kernel_(numerics.pair_kernel == "full") {}

void ForceField::bind(const State& s) {
  inv_mass_.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) inv_mass_[i] = 1.0 / species_.mass(s.species[i]);
}

bool ForceField::needs_rebuild(const State& s) const {
  const std::size_t n = s.size();
  if (s.ref_x.size() != n) return true;
  // Relative to the mean displacement (lane_sums.h). Once the packing as a whole has moved a
  // quarter box, rebuild anyway: the rebuild wraps the positions, which would otherwise
  // grow without bound under the drift of an arrested packing and lose precision.
  const RelativeDisplacement d =
      max_relative_displacement2(s.x.data(), s.y.data(), s.ref_x.data(), s.ref_y.data(), n);
  return d.max2 > half_skin2_ || d.mean2 > quarter_box2_;
}

void ForceField::rebuild(State& s, bool carry) const {
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.image_x[i] += box_.wrap(s.x[i]);
    s.image_y[i] += box_.wrap(s.y[i]);
  }
  s.ref_x = s.x;
  s.ref_y = s.y;
  s.pairs.rebuild(s.x, s.y, s.species, box_, species_, carry);
}

void ForceField::reorder(State& s) {
  const std::vector<IdPair> bridges = s.pairs.bridge_table(s.id);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.image_x[i] += box_.wrap(s.x[i]);
    s.image_y[i] += box_.wrap(s.y[i]);
  }
  const int nc = static_cast<int>(std::floor(box_.L() / species_.max_list_cut()));
  permute_disks(s, cell_order(s, box_, nc));
  bind(s);
  rebuild(s, false);
  s.pairs.set_bridges(bridges, s.id);
}

void ForceField::restore_list(State& s, const std::vector<IdPair>& bridges) const {
  s.pairs.rebuild(s.ref_x, s.ref_y, s.species, box_, species_, false);
  s.pairs.set_bridges(bridges, s.id);
}

PairForceSums ForceField::compute(State& s, const Environment& env, BridgeEvents* events) {
  if (needs_rebuild(s)) {
    rebuild(s, true);
    ++rebuilds_;
  }
  if (check_) {
    const auto missing = missing_pairs(s.pairs, s.x, s.y, s.species, box_, species_);
    if (!missing.empty()) {
      throw std::logic_error("neighbour check: pair (" + std::to_string(missing[0].first) + ", " +
                             std::to_string(missing[0].second) + ") is missing from the list");
    }
  }
  PairForceOptions opt;
  opt.bridges = capillary_ && env.bridges;
  opt.commit = true;
  opt.radius_scale = env.radius_scale;
  opt.threads = threads_;
  opt.events = events;
  if (full_kernel_) {
    return full_pair_forces(exponent_, s.x, s.y, s.fx, s.fy, full_list_, s.pairs, box_, species_,
                            bridge_, opt, lanes_);
  }
  return pair_forces(exponent_, s.x, s.y, s.fx, s.fy, s.pairs, box_, species_, bridge_, opt);
}

PairForceSums ForceField::measure(const State& s, const Environment& env) const {
  PairForceOptions opt;
  opt.bridges = capillary_ && env.bridges;
  opt.commit = false;
  opt.energy = true;
  opt.radius_scale = env.radius_scale;
  scratch_fx_.resize(s.size());
  scratch_fy_.resize(s.size());
  // The loop's signature takes a mutable list for committing; with commit off it only reads.
  auto& list = const_cast<NeighbourList&>(s.pairs);
  return pair_forces(exponent_, s.x, s.y, scratch_fx_, scratch_fy_, list, box_, species_, bridge_,
                     opt);
}

}  // namespace wetsim
