// The AVX2 build of the full-list kernel's rows for the run's laws (full_pair_rows_avx2.h).
// This file alone in the engine is compiled for AVX2 (see sim/CMakeLists.txt).
#include "forces/full_pair_rows_avx2.h"

#include "model/bridge_law.h"

namespace wetsim::full_rows {

RowsFunction rows_avx2_for(double exponent, bool bridges) {
  RowsFunction f = nullptr;
  for_law_and_scene(exponent, bridges, [&]<class Law, bool kBridges>() {
    f = &rows_avx2<Law, BridgeLaw, kBridges>;
  });
  return f;
}

}  // namespace wetsim::full_rows
