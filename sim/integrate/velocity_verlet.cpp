#include "integrate/velocity_verlet.h"

#include <algorithm>

#include "forces/lane_sums.h"
#include "forces/thread_parts.h"
#include "integrate/verlet_kernels.h"
#include "model/cosine_field.h"

namespace wetsim {
namespace {
constexpr std::size_t kDisksPerThread = 4096;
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
  // Each per-disk loop over the parts of thread_parts.h: the same operations on each disk
  // whatever the split, so these loops give the same bits for any split, and they are split
  // only where a part has enough disks to pay for waking a thread (a few microseconds here).
  const int parts =
      n >= kDisksPerThread * static_cast<std::size_t>(ff.threads()) ? ff.threads() : 1;
  for_parts(n, parts, [&](int, std::size_t a, std::size_t e) {
    verlet_kick_drift(e - a, h, dt, b, im + a, s.fx.data() + a, s.fy.data() + a, s.vx.data() + a,
                      s.vy.data() + a, s.x.data() + a, s.y.data() + a);
  });

  events_.clear();
  PairForceSums sums = ff.compute(s, env, exact_events_ ? &events_ : nullptr);
  // Placed now, while the velocities are those of the half step the drift used.
  if (!events_.empty()) {
    sums.bridge_loss += placement_.place(events_, s, ff, dt, env.radius_scale);
  }

  // The field first, in a loop of its own (it vectorises); the work sums after the kick, over
  // per-disk terms, in a fixed order.
  g_.resize(n);
  w_.resize(n);
  if (b != 0.0) dw_.resize(n);
  const double F_e = env.F_e, inv_L = ff.box().inv_L();
  for_parts(n, parts, [&](int, std::size_t a, std::size_t e) {
    double* g = g_.data() + a;
    if (F_e != 0.0) {
      evaluate_field(s.x.data() + a, e - a, F_e, inv_L, g);
    } else {
      std::fill(g, g + (e - a), 0.0);
    }
    if (b != 0.0) {
      verlet_close_drag(e - a, h, dt, b, im + a, g, s.field_fy.data() + a, s.fx.data() + a,
                        s.fy.data() + a, s.vx.data() + a, s.vy.data() + a, w_.data() + a,
                        dw_.data() + a);
    } else {
      verlet_close(e - a, h, dt, im + a, g, s.field_fy.data() + a, s.fx.data() + a, s.fy.data() + a,
                   s.vx.data() + a, s.vy.data() + a, w_.data() + a);
    }
  });
  double drag_work = 0.0;  // 0 + sum, as the running totals always had it
  if (b != 0.0) drag_work += sum4(dw_.data(), n);
  double work = 0.0;
  work += sum4(w_.data(), n);
  s.injected += work;
  s.drag_work += drag_work;
  if (!events_.empty()) placement_.apply(s, im);
  return sums;
}

}  // namespace wetsim
