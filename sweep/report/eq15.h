// The paper's master curve for the solidification force, Eq. (15):
//   F_s = -B (8 eps / L) ln sqrt(2 eps) sqrt(phi / (phi_rcp - phi)),
// B = 0.45 +- 0.05, phi_rcp = 0.84, fitted over 0.52 <= phi <= 0.82, eps ~ 0.005 .. 0.1.
#pragma once

#include <cmath>
#include <limits>

namespace wetsweep {

inline constexpr double kPaperB = 0.45;
inline constexpr double kPaperPhiRcp = 0.84;

inline double eq15_Fs(double phi, double eps, double L, double B = kPaperB,
                      double phi_rcp = kPaperPhiRcp) {
  if (!(phi < phi_rcp) || !(eps > 0) || !(L > 0)) return std::numeric_limits<double>::quiet_NaN();
  return -B * (8.0 * eps / L) * std::log(std::sqrt(2.0 * eps)) * std::sqrt(phi / (phi_rcp - phi));
}

}  // namespace wetsweep
