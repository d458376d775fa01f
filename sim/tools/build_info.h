// What `wetsim --version` adds to the version and commit: the pair kernels this binary holds
// and which of them this CPU runs (numerics.pair_kernel "full" picks the widest at run time).
#pragma once

#include <string>

namespace wetsim {

std::string kernels_text();

}  // namespace wetsim
