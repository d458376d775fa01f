#include "lane_sums.h"

namespace wetsim {

__attribute__((target_clones("avx2", "default"))) double max_displacement2(
    const double* __restrict x, const double* __restrict y, const double* __restrict rx,
    const double* __restrict ry, std::size_t n) {
  double m[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    for (int k = 0; k < 4; ++k) {
      const double dx = x[i + k] - rx[i + k], dy = y[i + k] - ry[i + k];
      const double d2 = dx * dx + dy * dy;
      m[k] = d2 > m[k] ? d2 : m[k];
    }
  }
  for (; i < n; ++i) {
    const double dx = x[i] - rx[i], dy = y[i] - ry[i];
    const double d2 = dx * dx + dy * dy;
    m[0] = d2 > m[0] ? d2 : m[0];
  }
  const double a = m[0] > m[1] ? m[0] : m[1], b = m[2] > m[3] ? m[2] : m[3];
  return a > b ? a : b;
}

}  // namespace wetsim
