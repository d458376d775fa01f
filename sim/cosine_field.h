// The shearing body force, Eq. (3): F_ex = e_y F_e cos(2 pi x / L), wavelength lambda = L.
// cos is evaluated by a polynomial that the compiler can inline and vectorise in the
// per-disk loops: it agrees with std::cos to about one ulp (tested), and it is the same
// arithmetic on every call, so runs stay reproducible bit for bit.
#pragma once

#include <cmath>

namespace wetsim {

// cos(2 pi u) for any finite u.
inline double cos_2pi(double u) {
  double w = u - std::nearbyint(u);  // [-1/2, 1/2]
  w = std::fabs(w);                  // [0, 1/2]
  double sign = 1.0;
  if (w > 0.25) {  // cos(2 pi w) = -cos(2 pi (1/2 - w))
    w = 0.5 - w;
    sign = -1.0;
  }
  // w in [0, 1/4]: theta in [0, pi/2]. Taylor series in theta^2 to theta^22 (remainder
  // below 2e-17).
  const double t = 6.283185307179586476925286766559 * w;
  const double t2 = t * t;
  double p = -1.0 / 1124000727777607680000.0;      // -1/22!
  p = p * t2 + 1.0 / 2432902008176640000.0;         // 1/20!
  p = p * t2 - 1.0 / 6402373705728000.0;            // -1/18!
  p = p * t2 + 1.0 / 20922789888000.0;              // 1/16!
  p = p * t2 - 1.0 / 87178291200.0;                 // -1/14!
  p = p * t2 + 1.0 / 479001600.0;                   // 1/12!
  p = p * t2 - 1.0 / 3628800.0;                     // -1/10!
  p = p * t2 + 1.0 / 40320.0;                       // 1/8!
  p = p * t2 - 1.0 / 720.0;                         // -1/6!
  p = p * t2 + 1.0 / 24.0;                          // 1/4!
  p = p * t2 - 0.5;                                 // -1/2!
  p = p * t2 + 1.0;
  return sign * p;
}

struct CosineField {
  double amplitude = 0;  // F_e
  double inv_L = 1;
  double at(double x) const { return amplitude * cos_2pi(x * inv_L); }
};

}  // namespace wetsim
