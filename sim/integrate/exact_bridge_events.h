// Bridge events placed inside the step (numerics.bridge_events = "exact", velocity Verlet).
// The pair loop decides formation and rupture on the positions after the drift, so without
// this a rupture is seen up to a step late: the bridge's pull F_c acted over the overshoot
// beyond s_c, and its potential F_c s vanished at s > s_c, so each rupture removed F_c s
// instead of eps = F_c s_c (first order in dt: 1.7 % of the energy injected at dt = 1e-3 in
// tests/test_bridge_events.cpp's sheared packing). Formation is the mirror image: the pull
// began a fraction of a step late.
//
// For each event the pair's surface separation is followed through the step in the relative
// coordinate along the centre line, as Verlet moved it: s0 before the step is recovered
// exactly from the half-step velocities (x1 = x0 + dt v_half), and under the bridge's own
// constant pull a = F_c (1/m_i + 1/m_j) the separation is quadratic in time, which gives
// the instant tau of the crossing (s = s_c for a rupture, s = 0 for a touch). Verlet gave the
// pair the bridge's displacement -a dt^2 / 2 and velocity change -a dt / 2 over a rupture
// step (0 and -a dt / 2 over a formation step); the exact ones are those of a pull acting
// over [0, tau] (rupture) or [tau, dt] (formation). The difference is applied along the
// centre line, split by the masses, so momentum is conserved exactly, and the energy booked
// is that of the event at its instant: eps per rupture, 0 per touch. For a pair alone the
// correction is exact to rounding; in a packing the other forces on the pair make the
// placement second order in dt, and with it the energy balance.
#pragma once

#include <cstdint>
#include <vector>

#include "forces/bridge_event.h"
#include "forces/force_field.h"
#include "state/state.h"

namespace wetsim {

class ExactBridgeEvents {
 public:
  // After the drift and the force evaluation (x, y at t + dt, vx, vy at t + dt/2): places
  // each event and keeps its correction. Returns the change to the step's bridge_loss (the
  // event's energy at its instant minus what the pair loop booked at the step's end).
  double place(const BridgeEvents& events, const State& s, const ForceField& ff, double dt,
               double radius_scale);
  // After the closing kick: moves and kicks each pair by its correction, in event order.
  void apply(State& s, const double* inv_mass) const;

 private:
  struct Correction {
    std::int32_t i, j;
    double ex, ey;  // unit vector from i to j
    double ds, du;  // change of the separation and of its rate
  };
  std::vector<Correction> corrections_;
};

}  // namespace wetsim
