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
// pull a = F_c (1/m_i + 1/m_j) (the bridge law's at the crossing, bridge_law.h; constant for
// the paper's law) the separation is quadratic in time, which gives the instant tau of the
// crossing (the law's rupture distance, s_c for the paper's, for a rupture; s = 0 for a
// touch). Verlet gave the pair the bridge's displacement -a dt^2 / 2 and velocity change
// -a dt / 2 over a rupture step (0 and -a dt / 2 over a formation step); the exact ones are
// those of a pull acting over [0, tau] (rupture) or [tau, dt] (formation). The difference is
// applied along the centre line, split by the masses, so momentum is conserved exactly, and
// the energy booked is that of the event at its instant: the law's potential at rupture (eps
// for the paper's), 0 per touch. For a pair alone the correction is exact to rounding; in a
// packing the other forces on the pair make the placement second order in dt, and with it
// the energy balance.
#pragma once

#include <algorithm>
#include <cmath>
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
  // place() under bridge law Bridge (bridge_law.h); place() is place_with<BridgeLaw>.
  template <class Bridge>
  double place_with(const BridgeEvents& events, const State& s, const ForceField& ff, double dt,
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

template <class Bridge>
double ExactBridgeEvents::place_with(const BridgeEvents& events, const State& s,
                                     const ForceField& ff, double dt, double radius_scale) {
  corrections_.clear();
  const Box& box = ff.box();
  const double* im = ff.inv_mass();
  const double s_c = ff.bridge().s_c;
  const double s_r = Bridge::rupture_distance(s_c);
  double loss_change = 0.0;
  for (const BridgeEvent& e : events) {
    const std::size_t i = static_cast<std::size_t>(e.i), j = static_cast<std::size_t>(e.j);
    const double dx1 = box.min_image(s.x[j] - s.x[i]);
    const double dy1 = box.min_image(s.y[j] - s.y[i]);
    const double r1 = std::sqrt(dx1 * dx1 + dy1 * dy1);
    const double sigma = radius_scale * ff.species().pair_by_index(e.kind).sigma;
    const double dx0 = dx1 - dt * (s.vx[j] - s.vx[i]);
    const double dy0 = dy1 - dt * (s.vy[j] - s.vy[i]);
    const double s0 = std::sqrt(dx0 * dx0 + dy0 * dy0) - sigma;
    const double s1 = e.s;
    // The pull's acceleration of the separation, taken constant at the crossing (bridge_law.h).
    const double a = Bridge::pull(e.ruptured ? s_r : 0.0, s_c) * (im[i] + im[j]);
    double tau = 0.0, ds = 0.0, du = 0.0;
    if (e.ruptured) {
      // s(t) = s0 + u0 t - a t^2 / 2 through s(dt) = s1; the first t with s = s_r.
      double loss = Bridge::potential(s0, s_c);  // already past s_r at the start: no pull
      if (s0 < s_r) {
        const double u0 = (s1 - s0) / dt + 0.5 * a * dt;
        const double d = s_r - s0;
        const double root = std::sqrt(std::max(0.0, u0 * u0 - 2.0 * a * d));
        tau = std::clamp(2.0 * d / (u0 + root), 0.0, dt);  // the small root, without cancellation
        loss = Bridge::potential(s_r, s_c);
      }
      ds = 0.5 * a * (dt - tau) * (dt - tau);
      du = a * (0.5 * dt - tau);
      loss_change += loss - Bridge::potential(s1, s_c);
    } else {
      // No bridge before: s moved linearly, s(t) = s0 + (s1 - s0) t / dt; touch at s = 0.
      double loss = -Bridge::potential(s0, s_c);  // touching at the start: pulled all step
      if (s0 > 0.0) {
        tau = std::clamp(dt * s0 / (s0 - s1), 0.0, dt);
        loss = 0.0;
      }
      ds = -0.5 * a * (dt - tau) * (dt - tau);
      du = a * (tau - 0.5 * dt);
      loss_change += loss + Bridge::potential(s1, s_c);
    }
    corrections_.push_back({e.i, e.j, dx1 / r1, dy1 / r1, ds, du});
  }
  return loss_change;
}

}  // namespace wetsim
