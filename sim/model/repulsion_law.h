// Soft-core repulsion, Eq. (2a) of the paper: F_r = C_ij delta^a for overlap
// delta = R_i + R_j - r_ij > 0, directed along the centre line (positive = pushes apart),
// with C_ij from Eq. (2b) (DiskSpecies). The exponent is a compile-time choice so the force
// loop carries no branch or pow() for it: a = 1/2 as printed (the default; docs/architecture.md,
// "The repulsion exponent") or a = 3/2 (Hertz). energy() is the potential
// C_ij delta^(a+1) / (a+1), zero at contact.
#pragma once

#include <array>
#include <cmath>
#include <utility>

#include "spec/variants.h"

namespace wetsim {

struct RepulsionHalf {  // a = 1/2
  static constexpr double kExponent = 0.5;
  template <class T>  // double, or a lane group of the SIMD kernel (same operations, same bits)
  static T force(T C_ij, T delta) {
    using std::sqrt;
    return C_ij * sqrt(delta);
  }
  static double energy(double C_ij, double delta) {
    return (2.0 / 3.0) * C_ij * delta * std::sqrt(delta);
  }
};

struct RepulsionThreeHalves {  // a = 3/2
  static constexpr double kExponent = 1.5;
  template <class T>
  static T force(T C_ij, T delta) {
    using std::sqrt;
    return C_ij * delta * sqrt(delta);
  }
  static double energy(double C_ij, double delta) {
    return 0.4 * C_ij * delta * delta * std::sqrt(delta);
  }
};

// Every law the force loops are compiled for, in one list: the one dispatch from a spec's
// exponent to a law is with_repulsion_law below, and the spec accepts exactly these exponents.
template <class... Laws>
struct RepulsionLawList {
  static constexpr std::array<double, sizeof...(Laws)> kExponents{Laws::kExponent...};
};
using RepulsionLaws = RepulsionLawList<RepulsionHalf, RepulsionThreeHalves>;
static_assert(RepulsionLaws::kExponents == kRepulsionExponents,
              "spec/variants.h's kRepulsionExponents must list the compiled laws");

namespace detail {
template <class F, class... Laws>
bool with_law(double exponent, F&& f, RepulsionLawList<Laws...>) {
  return ((exponent == Laws::kExponent ? (f.template operator()<Laws>(), true) : false) || ...);
}
}  // namespace detail

// Calls f.template operator()<Law>() for the law of this exponent; false if none is compiled.
template <class F>
bool with_repulsion_law(double exponent, F&& f) {
  return detail::with_law(exponent, std::forward<F>(f), RepulsionLaws{});
}

inline bool has_repulsion_law(double exponent) {
  return with_repulsion_law(exponent, []<class Law>() {});
}

}  // namespace wetsim
