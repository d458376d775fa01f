#include "integrate/gear_predictor_corrector.h"

#include "model/cosine_field.h"

namespace wetsim {
namespace {

struct Coefficients {
  double c0, c1, c3, c4, c5;  // c2 = 1
};
constexpr Coefficients kPlain{3.0 / 20.0, 251.0 / 360.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0};
constexpr Coefficients kWithDrag{3.0 / 16.0, 251.0 / 360.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0};

inline void predict(double& r0, double& r1, double& r2, double& r3, double& r4, double r5) {
  r0 += r1 + r2 + r3 + r4 + r5;
  r1 += 2.0 * r2 + 3.0 * r3 + 4.0 * r4 + 5.0 * r5;
  r2 += 3.0 * r3 + 6.0 * r4 + 10.0 * r5;
  r3 += 4.0 * r4 + 10.0 * r5;
  r4 += 5.0 * r5;
}

inline void correct(const Coefficients& c, double d, double& r0, double& r1, double& r2, double& r3,
                    double& r4, double& r5) {
  r0 += c.c0 * d;
  r1 += c.c1 * d;
  r2 += d;
  r3 += c.c3 * d;
  r4 += c.c4 * d;
  r5 += c.c5 * d;
}

}  // namespace

void GearPredictorCorrector::start(State& s, ForceField& ff, const Environment& env) {
  const std::size_t n = s.size();
  for (auto* g : {&s.gear_x, &s.gear_y}) {
    for (auto& v : *g) v.assign(n, 0.0);
  }
  ff.compute(s, env);
  const CosineField field{env.F_e, ff.box().inv_L()};
  const double* im = ff.inv_mass();
  const double h2 = 0.5 * dt_ * dt_;
  for (std::size_t i = 0; i < n; ++i) {
    s.field_fy[i] = env.F_e == 0.0 ? 0.0 : field.at(s.x[i]);
    s.fy[i] += s.field_fy[i];
    s.gear_x[0][i] = s.vx[i] * dt_;
    s.gear_y[0][i] = s.vy[i] * dt_;
    s.gear_x[1][i] = h2 * (s.fx[i] - env.drag * s.vx[i]) * im[i];
    s.gear_y[1][i] = h2 * (s.fy[i] - env.drag * s.vy[i]) * im[i];
  }
}

PairForceSums GearPredictorCorrector::step(State& s, ForceField& ff, const Environment& env) {
  const std::size_t n = s.size();
  auto& gx = s.gear_x;
  auto& gy = s.gear_y;
  dy_pred_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // The predicted y displacement, kept apart because a list rebuild may wrap y.
    dy_pred_[i] = gy[0][i] + gy[1][i] + gy[2][i] + gy[3][i] + gy[4][i];
    predict(s.x[i], gx[0][i], gx[1][i], gx[2][i], gx[3][i], gx[4][i]);
    predict(s.y[i], gy[0][i], gy[1][i], gy[2][i], gy[3][i], gy[4][i]);
  }

  const PairForceSums sums = ff.compute(s, env);

  const Coefficients& c = env.drag != 0.0 ? kWithDrag : kPlain;
  const CosineField field{env.F_e, ff.box().inv_L()};
  const bool field_on = env.F_e != 0.0;
  const double* im = ff.inv_mass();
  const double h2 = 0.5 * dt_ * dt_, inv_dt = 1.0 / dt_, b = env.drag;
  double work = 0.0, drag_work = 0.0;
  g_.assign(n, 0.0);
  if (field_on) evaluate_field(s.x.data(), n, field.amplitude, field.inv_L, g_.data());
  for (std::size_t i = 0; i < n; ++i) {
    const double g = g_[i];
    s.fy[i] += g;
    // Drag on the predicted velocity r1 / dt.
    const double ax = (s.fx[i] - b * gx[0][i] * inv_dt) * im[i];
    const double ay = (s.fy[i] - b * gy[0][i] * inv_dt) * im[i];
    correct(c, h2 * ax - gx[1][i], s.x[i], gx[0][i], gx[1][i], gx[2][i], gx[3][i], gx[4][i]);
    const double d_y = h2 * ay - gy[1][i];
    correct(c, d_y, s.y[i], gy[0][i], gy[1][i], gy[2][i], gy[3][i], gy[4][i]);
    const double v2_before = s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i];
    s.vx[i] = gx[0][i] * inv_dt;
    s.vy[i] = gy[0][i] * inv_dt;
    work += 0.5 * (s.field_fy[i] + g) * (dy_pred_[i] + c.c0 * d_y);
    // Trapezoid of b v^2 over the step (second order, like Verlet's half-step velocity).
    drag_work += 0.5 * b * (v2_before + s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]) * dt_;
    s.field_fy[i] = g;
  }
  s.injected += work;
  s.drag_work += drag_work;
  return sums;
}

}  // namespace wetsim
