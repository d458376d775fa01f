// A bridge law of the tests' own (test_bridge_law.cpp), added through sim/model/bridge_law.h's
// interface to show that a law is written once and every loop takes it: a pull that falls
// linearly with the gap, F_c (1 - s / s_c), and a bridge that ends at half the paper's rupture
// distance. Its potential F_c (s - s^2 / (2 s_c)) is zero at touch and F_c (3/8) s_c at rupture.
// The full kernel's SIMD rows are built for it in files compiled as the engine's are
// (bridge_law_rows_avx2.cpp, bridge_law_rows_avx512.cpp; tests/CMakeLists.txt).
#pragma once

#include "forces/full_pair_rows.h"
#include "model/capillary_bridge.h"

namespace wetsim::test_laws {

struct FallingPull {
  template <class T>
  static T rupture_distance(T s_c) {
    return T(0.5) * s_c;
  }
  template <class T>
  static T pull(T s, T s_c) {
    return T(kCapillaryForce) * (T(1.0) - s / s_c);
  }
  template <class T>
  static T potential(T s, T s_c) {
    return T(kCapillaryForce) * (s - s * s / (T(2.0) * s_c));
  }
};

// The AVX2 and AVX-512 rows built with FallingPull, for the exponent's repulsion law, bridges on.
full_rows::RowsFunction falling_pull_rows_avx2(double exponent);
full_rows::RowsFunction falling_pull_rows_avx512(double exponent);

}  // namespace wetsim::test_laws
