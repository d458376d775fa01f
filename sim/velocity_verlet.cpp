#include "velocity_verlet.h"

#include "cosine_field.h"
#include "lane_sums.h"

namespace wetsim {
namespace {

// The closing half kick with the field at the new positions. Drag and field are template
// switches so that each scene's loop has no branch and vectorises.
template <bool kDrag, bool kField>
void close_step(State& s, const double* im, const CosineField& field, double dt, double b,
                std::vector<double>& g_new, std::vector<double>& w_terms,
                std::vector<double>& dw_terms, double& work, double& drag_work) {
  const std::size_t n = s.size();
  w_terms.resize(n);
  if (kDrag) dw_terms.resize(n);
  double* wt = w_terms.data();
  double* dwt = dw_terms.data();
  // The field first, in a loop of its own: without a reduction in it, it vectorises (strict
  // IEEE arithmetic forbids vectorising the sums below).
  g_new.resize(n);
  if constexpr (kField) evaluate_field(s.x.data(), n, field.amplitude, field.inv_L, g_new.data());
  const double h = 0.5 * dt;
  double* vx = s.vx.data();
  double* vy = s.vy.data();
  const double* fx = s.fx.data();
  double* fy = s.fy.data();
  double* gy = s.field_fy.data();
  // Per-disk terms of the work sums here, the sums after the loop: so this loop vectorises.
  for (std::size_t i = 0; i < n; ++i) {
    const double g = kField ? g_new[i] : 0.0;
    wt[i] = 0.5 * (gy[i] + g) * dt * vy[i];  // trapezoid over the drift (vy is v_half here)
    gy[i] = g;
    const double fyi = fy[i] + g;
    fy[i] = fyi;
    if constexpr (kDrag) {
      dwt[i] = b * (vx[i] * vx[i] + vy[i] * vy[i]) * dt;
      const double den = 1.0 / (1.0 + h * b * im[i]);
      vx[i] = (vx[i] + h * fx[i] * im[i]) * den;
      vy[i] = (vy[i] + h * fyi * im[i]) * den;
    } else {
      vx[i] += h * fx[i] * im[i];
      vy[i] += h * fyi * im[i];
    }
  }
  work += sum4(wt, n);
  if (kDrag) drag_work += sum4(dwt, n);
}

}  // namespace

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
  const double* fx = s.fx.data();
  const double* fy = s.fy.data();
  for (std::size_t i = 0; i < n; ++i) {  // half kick (drag explicit here), drift
    vx[i] += h * (fx[i] - b * vx[i]) * im[i];
    vy[i] += h * (fy[i] - b * vy[i]) * im[i];
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
  }

  const PairForceSums sums = ff.compute(s, env);

  const CosineField field{env.F_e, ff.box().inv_L()};
  double work = 0.0, drag_work = 0.0;
  const bool drag = b != 0.0, field_on = env.F_e != 0.0;
  if (drag && field_on) close_step<true, true>(s, im, field, dt, b, g_, w_, dw_, work, drag_work);
  if (drag && !field_on) close_step<true, false>(s, im, field, dt, b, g_, w_, dw_, work, drag_work);
  if (!drag && field_on) close_step<false, true>(s, im, field, dt, b, g_, w_, dw_, work, drag_work);
  if (!drag && !field_on)
    close_step<false, false>(s, im, field, dt, b, g_, w_, dw_, work, drag_work);
  s.injected += work;
  s.drag_work += drag_work;
  return sums;
}

}  // namespace wetsim
