#include "velocity_verlet.h"

#include "cosine_field.h"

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
  double* x = s.x.data();
  double* y = s.y.data();
  double* vx = s.vx.data();
  double* vy = s.vy.data();
  double* fx = s.fx.data();
  double* fy = s.fy.data();

  for (std::size_t i = 0; i < n; ++i) {  // half kick (drag explicit here), drift
    vx[i] += h * (fx[i] - b * vx[i]) * im[i];
    vy[i] += h * (fy[i] - b * vy[i]) * im[i];
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
  }

  const PairForceSums sums = ff.compute(s, env);

  const CosineField field{env.F_e, ff.box().inv_L()};
  double* gy = s.field_fy.data();
  double work = 0.0, drag_work = 0.0;
  const bool field_on = env.F_e != 0.0;
  for (std::size_t i = 0; i < n; ++i) {  // field at the new positions, closing half kick
    const double g = field_on ? field.at(x[i]) : 0.0;
    work += 0.5 * (gy[i] + g) * dt * vy[i];  // trapezoid over the drift (vy is v_half here)
    gy[i] = g;
    fy[i] += g;
    if (b != 0.0) {
      drag_work += b * (vx[i] * vx[i] + vy[i] * vy[i]) * dt;
      const double den = 1.0 / (1.0 + h * b * im[i]);
      vx[i] = (vx[i] + h * fx[i] * im[i]) * den;
      vy[i] = (vy[i] + h * fy[i] * im[i]) * den;
    } else {
      vx[i] += h * fx[i] * im[i];
      vy[i] += h * fy[i] * im[i];
    }
  }
  s.injected += work;
  s.drag_work += drag_work;
  return sums;
}

}  // namespace wetsim
