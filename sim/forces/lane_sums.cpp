#include "forces/lane_sums.h"

#include "model/cpu_dispatch.h"

namespace wetsim {

WETSIM_CLONES RelativeDisplacement max_relative_displacement2(const double* __restrict x,
                                                              const double* __restrict y,
                                                              const double* __restrict rx,
                                                              const double* __restrict ry,
                                                              std::size_t n) {
  RelativeDisplacement out;
  if (n == 0) return out;
  double sx[4] = {0, 0, 0, 0}, sy[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    for (int k = 0; k < 4; ++k) {
      sx[k] += x[i + k] - rx[i + k];
      sy[k] += y[i + k] - ry[i + k];
    }
  }
  for (; i < n; ++i) {
    sx[0] += x[i] - rx[i];
    sy[0] += y[i] - ry[i];
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  const double cx = ((sx[0] + sx[1]) + (sx[2] + sx[3])) * inv_n;
  const double cy = ((sy[0] + sy[1]) + (sy[2] + sy[3])) * inv_n;
  double m[4] = {0, 0, 0, 0};
  for (i = 0; i + 4 <= n; i += 4) {
    for (int k = 0; k < 4; ++k) {
      const double dx = x[i + k] - rx[i + k] - cx, dy = y[i + k] - ry[i + k] - cy;
      const double d2 = dx * dx + dy * dy;
      m[k] = d2 > m[k] ? d2 : m[k];
    }
  }
  for (; i < n; ++i) {
    const double dx = x[i] - rx[i] - cx, dy = y[i] - ry[i] - cy;
    const double d2 = dx * dx + dy * dy;
    m[0] = d2 > m[0] ? d2 : m[0];
  }
  const double a = m[0] > m[1] ? m[0] : m[1], b = m[2] > m[3] ? m[2] : m[3];
  out.max2 = a > b ? a : b;
  out.mean2 = cx * cx + cy * cy;
  return out;
}

}  // namespace wetsim
