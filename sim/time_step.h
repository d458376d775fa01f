// Default time step from the stiffest contact (DESIGN section 3). The hardest contact a run
// holds for long is a pair pressed together by one bridge: overlap delta0 = (F_c / C_ij)^(1/a),
// stiffness k = a C_ij delta0^(a-1), period T = 2 pi sqrt(mu / k) with the reduced mass mu.
// For a = 1/2 the stiffness grows without bound as delta -> 0, but the force there is tiny;
// the loaded contact is what limits the error: dt <= T / kStepsPerPeriod over the pairs.
// The rupture distance must be resolved too: a bridge forms and breaks inside a step, which
// costs about F_c v dt / 2 of energy per event (first order in dt). With dt <= s_c / (10 v_ref),
// v_ref = 1 (the fastest relative speeds of the fluidized state), that error
// stays near 5 % of eps per event at v = 1. Measured: with a = 3/2 and the contact bound alone
// (7.4e-3) every run of the phi = 0.7 ramp tripped the energy guard (10 %) within 160 tau.
// The result is rounded down to two significant digits: 1.0e-3 for a = 1/2 and for a = 3/2 at
// eps = 0.01, 5.0e-4 at eps = 0.005, 1.0e-5 at eps = 1e-4.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "capillary_bridge.h"
#include "disk_species.h"

namespace wetsim {

inline constexpr double kStepsPerPeriod = 100.0;
inline constexpr double kRuptureSteps = 10.0;  // steps to cross s_c at the speed v_ref
inline constexpr double kReferenceSpeed = 1.0;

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
  const double raw = std::min(t / kStepsPerPeriod, s_c / (kRuptureSteps * kReferenceSpeed));
  const double scale = std::pow(10.0, std::floor(std::log10(raw)) - 1.0);
  return std::floor(raw / scale) * scale;
}

}  // namespace wetsim
