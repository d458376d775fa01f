#include "integrate/exact_bridge_events.h"

#include <algorithm>
#include <cmath>

#include "model/capillary_bridge.h"

namespace wetsim {

double ExactBridgeEvents::place(const BridgeEvents& events, const State& s, const ForceField& ff,
                                double dt, double radius_scale) {
  corrections_.clear();
  const Box& box = ff.box();
  const double* im = ff.inv_mass();
  const double s_c = ff.bridge().s_c;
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
    const double a = kCapillaryForce * (im[i] + im[j]);
    double tau = 0.0, ds = 0.0, du = 0.0;
    if (e.ruptured) {
      // s(t) = s0 + u0 t - a t^2 / 2 through s(dt) = s1; the first t with s = s_c.
      double loss = kCapillaryForce * s0;  // already past s_c at the start: no pull this step
      if (s0 < s_c) {
        const double u0 = (s1 - s0) / dt + 0.5 * a * dt;
        const double d = s_c - s0;
        const double root = std::sqrt(std::max(0.0, u0 * u0 - 2.0 * a * d));
        tau = std::clamp(2.0 * d / (u0 + root), 0.0, dt);  // the small root, without cancellation
        loss = kCapillaryForce * s_c;
      }
      ds = 0.5 * a * (dt - tau) * (dt - tau);
      du = a * (0.5 * dt - tau);
      loss_change += loss - kCapillaryForce * s1;
    } else {
      // No bridge before: s moved linearly, s(t) = s0 + (s1 - s0) t / dt; touch at s = 0.
      double loss = -kCapillaryForce * s0;  // touching at the start: the pull acts all step
      if (s0 > 0.0) {
        tau = std::clamp(dt * s0 / (s0 - s1), 0.0, dt);
        loss = 0.0;
      }
      ds = -0.5 * a * (dt - tau) * (dt - tau);
      du = a * (tau - 0.5 * dt);
      loss_change += loss + kCapillaryForce * s1;
    }
    corrections_.push_back({e.i, e.j, dx1 / r1, dy1 / r1, ds, du});
  }
  return loss_change;
}

void ExactBridgeEvents::apply(State& s, const double* inv_mass) const {
  for (const Correction& c : corrections_) {
    const std::size_t i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    // Shares m_j / M and m_i / M: equal and opposite momenta.
    const double wi = inv_mass[i] / (inv_mass[i] + inv_mass[j]);
    const double wj = inv_mass[j] / (inv_mass[i] + inv_mass[j]);
    s.x[i] -= wi * c.ds * c.ex;
    s.y[i] -= wi * c.ds * c.ey;
    s.x[j] += wj * c.ds * c.ex;
    s.y[j] += wj * c.ds * c.ey;
    s.vx[i] -= wi * c.du * c.ex;
    s.vy[i] -= wi * c.du * c.ey;
    s.vx[j] += wj * c.du * c.ex;
    s.vy[j] += wj * c.du * c.ey;
  }
}

}  // namespace wetsim
