// Default time step from the stiffest contact (docs/architecture.md, "Numerics"). The hardest
// contact a run holds for long is a pair pressed together by one bridge: overlap delta0 = (F_c /
// C_ij)^(1/a), stiffness k = a C_ij delta0^(a-1), period T = 2 pi sqrt(mu / k) with the reduced
// mass mu. For a = 1/2 the stiffness grows without bound as delta -> 0, but the force there is
// tiny; the loaded contact is what limits the error: dt <= T / kStepsPerPeriod over the pairs. The
// rupture distance must be resolved too: a bridge forms and breaks inside a step, which costs about
// F_c v dt / 2 of energy per event, so the energy balance is first order in dt. dt <= s_c / (n_a
// v_ref), v_ref = 1 (the fastest relative speeds of the fluidized state), with n_a taken from the
// accuracy ladder (`wetsim bench accuracy`, docs/accuracy_ladder.csv, its verdict in
// ladder_verdict.h): the largest rung whose <Delta v_y> and energy balance are both within 1 % is
// dt = 1e-3 = s_c / 10 for a = 1/2 (balance 0.93 %; <Delta v_y> holds to 5e-3) and 2.5e-4 = s_c /
// 40 for a = 3/2 (balance 0.55 %, 1.09 % at s_c / 20). Both integrators give the same verdict.
// tests/test_ladder_verdict.cpp checks that this rule reproduces it. The result is rounded down to
// two significant digits: 1.0e-3 for a = 1/2 at eps = 0.01, 5.0e-4 at eps = 0.005, 1.0e-5 at eps =
// 1e-4; 2.5e-4 for a = 3/2 at eps = 0.01.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/capillary_bridge.h"
#include "model/disk_species.h"
#include "model/model_constants.h"
#include "spec/run_spec.h"

namespace wetsim {

inline constexpr double kStepsPerPeriod = 100.0;
inline constexpr double kReferenceSpeed = 1.0;

// n_a: steps to cross s_c at the speed v_ref (from the ladder, see above)
inline double rupture_steps(double exponent) { return exponent == 1.5 ? 40.0 : 10.0; }

inline double loaded_contact_period(const DiskSpecies& sp, double exponent, int si, int sj) {
  const PairConstants& pc = sp.pair(si, sj);
  const double mu = sp.mass(si) * sp.mass(sj) / (sp.mass(si) + sp.mass(sj));
  const double delta0 = std::pow(kCapillaryForce / pc.C_ij, 1.0 / exponent);
  const double k = exponent * pc.C_ij * std::pow(delta0, exponent - 1.0);
  return 2.0 * std::numbers::pi * std::sqrt(mu / k);
}

inline double default_time_step(const DiskSpecies& sp, double exponent, double s_c) {
  double t = loaded_contact_period(sp, exponent, 0, 0);
  t = std::min(t, loaded_contact_period(sp, exponent, 0, 1));
  t = std::min(t, loaded_contact_period(sp, exponent, 1, 1));
  const double raw =
      std::min(t / kStepsPerPeriod, s_c / (rupture_steps(exponent) * kReferenceSpeed));
  const double scale = std::pow(10.0, std::floor(std::log10(raw)) - 1.0);
  return std::floor(raw / scale) * scale;
}

// The dt a run uses: the spec's, or the default above for its model.
inline double spec_time_step(const RunSpec& spec) {
  if (spec.numerics.dt > 0) return spec.numerics.dt;
  const ModelConstants k(spec.model, spec.numerics.skin);
  // Repulsion-only scenes have no rupture distance to resolve.
  const double s_c = spec.model.capillary ? k.rupture_distance : 1.0;
  return default_time_step(k.species, spec.model.exponent, s_c);
}

// The smallest skin that keeps every live bridge in the list: a bridged pair at gap s_c opens
// by its relative speed times dt before the pair loop sees it rupture, and must still be in
// the list then (else: "live bridge fell out"). Relative speeds of the sheared packings stay
// below kMaxRelativeSpeed = 3 (the fastest head-on collisions of the hard-case tests), so the
// skin must exceed 3 dt: 0.003 at the default dt = 1e-3, far below the 0.3 in use.
inline constexpr double kMaxRelativeSpeed = 3.0;
inline double minimum_skin(const RunSpec& spec) { return kMaxRelativeSpeed * spec_time_step(spec); }

}  // namespace wetsim
