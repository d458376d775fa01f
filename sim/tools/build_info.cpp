#include "tools/build_info.h"

#include <fmt/format.h>

#include <stdexcept>

#include "forces/full_pair_kernel.h"

namespace wetsim {

std::string kernels_text() {
  std::string runs;
  for (const PairKernelLanes l :
       {PairKernelLanes::kAvx512, PairKernelLanes::kAvx2, PairKernelLanes::kScalar}) {
    runs += fmt::format("{}{} {}", runs.empty() ? "" : ", ", lanes_name(l),
                        cpu_has_lanes(l) ? "yes" : "no");
  }
  std::string picked;
  try {
    picked = lanes_name(pair_kernel_lanes());
  } catch (const std::runtime_error& e) {  // WETSIM_PAIR_LANES names no build
    picked = e.what();
  }
  return fmt::format("full pair kernel lanes on this CPU: {}; a run uses {}", runs, picked);
}

}  // namespace wetsim
