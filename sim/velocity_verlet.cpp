#include "velocity_verlet.h"

#include <algorithm>

#include "cosine_field.h"
#include "lane_sums.h"
#include "verlet_kernels.h"

namespace wetsim {

void VelocityVerlet::start(State& s, ForceField& ff, const Environment& env) {
  ff.compute(s, env);
  const CosineField field{env.F_e, ff.box().inv_L()};
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.field_fy[i] = env.F_e == 0.0 ? 0.0 : field.at(s.x[i]);
    s.fy[i] += s.field_fy[i];
  }
}

PairForceSums VelocityVerlet::step(State& s, ForceField& ff, const Environment& env) {
  const std::size_t n = s.size();
  const double dt = dt_, h = 0.5 * dt_, b = env.drag;
  const double* im = ff.inv_mass();
  verlet_kick_drift(n, h, dt, b, im, s.fx.data(), s.fy.data(), s.vx.data(), s.vy.data(),
                    s.x.data(), s.y.data());

  const PairForceSums sums = ff.compute(s, env);

  // The field first, in a loop of its own (it vectorises); the work sums after the kick, over
  // per-disk terms, in a fixed order.
  g_.resize(n);
  if (env.F_e != 0.0) {
    evaluate_field(s.x.data(), n, env.F_e, ff.box().inv_L(), g_.data());
  } else {
    std::fill(g_.begin(), g_.end(), 0.0);
  }
  w_.resize(n);
  double drag_work = 0.0;
  if (b != 0.0) {
    dw_.resize(n);
    verlet_close_drag(n, h, dt, b, im, g_.data(), s.field_fy.data(), s.fx.data(), s.fy.data(),
                      s.vx.data(), s.vy.data(), w_.data(), dw_.data());
    drag_work += sum4(dw_.data(), n);  // 0 + sum, as the running totals always had it
  } else {
    verlet_close(n, h, dt, im, g_.data(), s.field_fy.data(), s.fx.data(), s.fy.data(),
                 s.vx.data(), s.vy.data(), w_.data());
  }
  double work = 0.0;
  work += sum4(w_.data(), n);
  s.injected += work;
  s.drag_work += drag_work;
  return sums;
}

}  // namespace wetsim
