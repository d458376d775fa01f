// Hand-made scenes for the dynamics tests (test_dynamics.cpp): a State filled disk by disk,
// its ForceField and Integrator, and the energies and momenta the tests compare.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "forces/force_field.h"
#include "integrate/integrator.h"
#include "model/disk_species.h"
#include "spec/run_spec.h"
#include "state/rng.h"
#include "state/state.h"

namespace wetsim::testing {

inline void add_disk(State& s, int species, double x, double y, double vx, double vy) {
  s.id.push_back(static_cast<std::int32_t>(s.id.size()));
  s.species.push_back(static_cast<std::uint8_t>(species));
  s.x.push_back(x);
  s.y.push_back(y);
  s.vx.push_back(vx);
  s.vy.push_back(vy);
  for (auto* v : {&s.fx, &s.fy, &s.field_fy}) v->push_back(0.0);
  s.image_x.push_back(0);
  s.image_y.push_back(0);
}

struct Scene {
  ModelParams model;
  NumericsParams numerics;
  Environment env;
  State s;
  std::unique_ptr<ForceField> ff;
  std::unique_ptr<Integrator> integ;
  PairForceSums totals;  // ruptures and formed summed over steps, max_overlap the largest

  Scene(double L, double eps, double exponent, bool capillary) {
    model.L = L;
    model.epsilon = eps;
    model.exponent = exponent;
    model.capillary = capillary;
  }
  // Call once the disks are in place.
  void start(const std::string& integrator, double dt) {
    numerics.integrator = integrator;
    numerics.dt = dt;
    ff = std::make_unique<ForceField>(ModelConstants(model, numerics.skin), model, numerics);
    ff->bind(s);
    ff->rebuild(s, false);
    integ = make_integrator(integrator, dt, bridge_event_timing(numerics));
    integ->start(s, *ff, env);
  }
  PairForceSums step() {
    const PairForceSums r = integ->step(s, *ff, env);
    totals.ruptures += r.ruptures;
    totals.formed += r.formed;
    totals.max_overlap = std::max(totals.max_overlap, r.max_overlap);
    return r;
  }
  double dt() const { return integ->dt(); }
  double mass(std::size_t i) const { return ff->species().mass(s.species[i]); }
  double kinetic() const {
    double e = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      e += 0.5 * mass(i) * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    }
    return e;
  }
  double potential() const { return ff->measure(s, env).potential; }
  double energy() const { return kinetic() + potential(); }
  double momentum_x() const {
    double p = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) p += mass(i) * s.vx[i];
    return p;
  }
  double momentum_y() const {
    double p = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) p += mass(i) * s.vy[i];
    return p;
  }
  double field_force_y() const {
    double f = 0.0;
    for (double g : s.field_fy) f += g;
    return f;
  }
};

// Two disks i = 0, 1 on a line (separation along x), as a relative coordinate.
struct PairView {
  const Scene& sc;
  double sigma() const {
    const DiskSpecies& sp = sc.ff->species();
    return sp.radius(sc.s.species[0]) + sp.radius(sc.s.species[1]);
  }
  double reduced_mass() const {
    const double m0 = sc.mass(0), m1 = sc.mass(1);
    return m0 * m1 / (m0 + m1);
  }
  // Surface separation r - R_i - R_j under minimum image.
  double gap() const {
    const Box& b = sc.ff->box();
    const double dx = b.min_image(sc.s.x[1] - sc.s.x[0]);
    const double dy = b.min_image(sc.s.y[1] - sc.s.y[0]);
    return std::sqrt(dx * dx + dy * dy) - sigma();
  }
  // Kinetic energy of the relative motion (centre-of-mass frame).
  double relative_kinetic() const {
    const double dvx = sc.s.vx[1] - sc.s.vx[0], dvy = sc.s.vy[1] - sc.s.vy[0];
    return 0.5 * reduced_mass() * (dvx * dvx + dvy * dvy);
  }
};

// Head-on pair of species a, b at surface gap `gap`, moving towards each other with relative
// kinetic energy E_rel and the centre of mass at rest.
inline void place_head_on(Scene& sc, int a, int b, double gap, double E_rel) {
  const DiskSpecies sp(sc.model.radius_ratio, sc.model.C, sc.model.epsilon, 0.3);
  const double m0 = sp.mass(a), m1 = sp.mass(b);
  const double mu = m0 * m1 / (m0 + m1);
  const double V = std::sqrt(2.0 * E_rel / mu);  // closing speed
  const double sigma = sp.radius(a) + sp.radius(b);
  const double c = 0.5 * sc.model.L;
  add_disk(sc.s, a, c - 0.5 * (sigma + gap), c, V * m1 / (m0 + m1), 0.0);
  add_disk(sc.s, b, c + 0.5 * (sigma + gap), c, -V * m0 / (m0 + m1), 0.0);
}

// n x n square lattice of spacing L / n, species as a checkerboard (n even keeps it periodic),
// positions jittered by +-jitter, velocity components uniform in +-vmax.
inline void place_lattice(Scene& sc, int n, double jitter, double vmax, std::uint64_t seed) {
  Rng rng(seed);
  const double a = sc.model.L / n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = (i + 0.5) * a + jitter * (2.0 * rng.uniform() - 1.0);
      const double y = (j + 0.5) * a + jitter * (2.0 * rng.uniform() - 1.0);
      const double vx = vmax * (2.0 * rng.uniform() - 1.0);
      const double vy = vmax * (2.0 * rng.uniform() - 1.0);
      add_disk(sc.s, (i + j) % 2, x, y, vx, vy);
    }
  }
}

// Gear's update of the total momentum is linear in the summed force (the pair forces cancel),
// so sum_i m_i r_k,i evolves as Gear on one particle of unit mass driven by F(t) = sum of the
// field at the predicted positions. This replays that recursion.
struct GearMomentum {
  double dt, p[5];  // p[k] = sum m r_(k+1)
  GearMomentum(double dt_, double p0, double f0)
      : dt(dt_), p{dt_ * p0, 0.5 * dt_ * dt_ * f0, 0, 0, 0} {}
  void step(double f) {
    p[0] += 2 * p[1] + 3 * p[2] + 4 * p[3] + 5 * p[4];
    p[1] += 3 * p[2] + 6 * p[3] + 10 * p[4];
    p[2] += 4 * p[3] + 10 * p[4];
    p[3] += 5 * p[4];
    const double d = 0.5 * dt * dt * f - p[1];
    p[0] += 251.0 / 360.0 * d;
    p[1] += d;
    p[2] += 11.0 / 18.0 * d;
    p[3] += 1.0 / 6.0 * d;
    p[4] += 1.0 / 60.0 * d;
  }
  double momentum() const { return p[0] / dt; }
};

}  // namespace wetsim::testing
