#include "model/cosine_field.h"

#include "model/cpu_dispatch.h"

namespace wetsim {

WETSIM_CLONES void evaluate_field(const double* x, std::size_t n, double amplitude, double inv_L,
                                  double* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = amplitude * cos_2pi(x[i] * inv_L);
}

}  // namespace wetsim
