// The full kernel's AVX512 rows built with the tests' FallingPull (falling_pull.h), in a file
// compiled for AVX512 alone, as sim/forces/full_pair_rows_avx512.cpp is.
#include "falling_pull.h"
#include "forces/full_pair_rows_avx512.h"

namespace wetsim::test_laws {

full_rows::RowsFunction falling_pull_rows_avx512(double exponent) {
  full_rows::RowsFunction f = nullptr;
  full_rows::for_law_and_scene(exponent, true, [&]<class Law, bool kBridges>() {
    f = &full_rows::rows_avx512<Law, FallingPull, kBridges>;
  });
  return f;
}

}  // namespace wetsim::test_laws
