#include "integrate/exact_bridge_events.h"

#include "model/bridge_law.h"

namespace wetsim {

double ExactBridgeEvents::place(const BridgeEvents& events, const State& s, const ForceField& ff,
                                double dt, double radius_scale) {
  return place_with<BridgeLaw>(events, s, ff, dt, radius_scale);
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
