// Default time step from the stiffest contact (DESIGN section 3). The hardest contact a run
// holds for long is a pair pressed together by one bridge: overlap delta0 = (F_c / C_ij)^(1/a),
// stiffness k = a C_ij delta0^(a-1), period T = 2 pi sqrt(mu / k) with the reduced mass mu.
// For a = 1/2 the stiffness grows without bound as delta -> 0, but the force there is tiny;
// the loaded contact is what limits the error. dt = min over pairs of T / kStepsPerPeriod,
// rounded down to two significant digits: 1.0e-3 for a = 1/2 (about 100 steps per period).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "capillary_bridge.h"
#include "disk_species.h"

namespace wetsim {

inline constexpr double kStepsPerPeriod = 100.0;

inline double loaded_contact_period(const DiskSpecies& sp, double exponent, int si, int sj) {
  const PairConstants& pc = sp.pair(si, sj);
  const double mu = sp.mass(si) * sp.mass(sj) / (sp.mass(si) + sp.mass(sj));
  const double delta0 = std::pow(kCapillaryForce / pc.C_ij, 1.0 / exponent);
  const double k = exponent * pc.C_ij * std::pow(delta0, exponent - 1.0);
  return 2.0 * std::numbers::pi * std::sqrt(mu / k);
}

inline double default_time_step(const DiskSpecies& sp, double exponent) {
  double t = loaded_contact_period(sp, exponent, 0, 0);
  t = std::min(t, loaded_contact_period(sp, exponent, 0, 1));
  t = std::min(t, loaded_contact_period(sp, exponent, 1, 1));
  const double raw = t / kStepsPerPeriod;
  const double scale = std::pow(10.0, std::floor(std::log10(raw)) - 1.0);
  return std::floor(raw / scale) * scale;
}

}  // namespace wetsim
