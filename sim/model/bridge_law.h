// What a capillary bridge does while it exists and when it ends, written once for every loop
// that evaluates bridges: the half loop (forces/half_pair_loop.h), the full-list kernel's
// scalar, AVX2 and AVX-512 rows (forces/full_pair_rows_*.h) and the bridge events placed
// inside the step (integrate/exact_bridge_events.h). A law is a type with three members,
// templated on T, which is double or a lane group of a SIMD build (the same operations, so the
// same bits on every build, as the repulsion laws of repulsion_law.h):
//   rupture_distance(s_c)  the surface separation beyond which a held bridge ends; at most s_c,
//                          the reach the neighbour list is built for (model_constants.h)
//   pull(s, s_c)           the attraction while the bridge exists, >= 0 (force units, F_c = 1)
//   potential(s, s_c)      its potential, zero at touch (s = 0), d potential / ds = pull
// T offers T(double) (a broadcast), + - * /, sqrt and >. A bridge forms at touch whatever the
// law (r^2 <= (R_i + R_j)^2), and ends where stretched_past() (capillary_bridge.h): that is
// the model's hysteresis. The events take the pull as constant over the fraction of a step they
// correct, at its value at the crossing: exact for a constant pull, second order in dt for one
// that varies with s. Adding a law: docs/architecture.md, "Adding a bridge law".
#pragma once

#include "model/capillary_bridge.h"

namespace wetsim {

// Eq. (1) of the paper: the constant pull F_c from touch to rupture at s > s_c, so a bridge
// stretched from touch to rupture dissipates eps = F_c s_c.
struct ConstantPull {
  template <class T>
  static T rupture_distance(T s_c) {
    return s_c;
  }
  template <class T>
  static T pull(T /*s*/, T /*s_c*/) {
    return T(kCapillaryForce);
  }
  template <class T>
  static T potential(T s, T /*s_c*/) {
    return T(kCapillaryForce) * s;
  }
};

// The law every run is compiled with. A second one would be chosen by a spec field and a
// dispatch, as the repulsion exponent is (with_repulsion_law).
using BridgeLaw = ConstantPull;

}  // namespace wetsim
