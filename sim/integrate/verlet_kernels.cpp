#include "integrate/verlet_kernels.h"

#include "model/cpu_dispatch.h"

namespace wetsim {

WETSIM_CLONES void verlet_kick_drift(std::size_t n, double h, double dt, double b,
                                     const double* __restrict im, const double* __restrict fx,
                                     const double* __restrict fy, double* __restrict vx,
                                     double* __restrict vy, double* __restrict x,
                                     double* __restrict y) {
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += h * (fx[i] - b * vx[i]) * im[i];
    vy[i] += h * (fy[i] - b * vy[i]) * im[i];
    x[i] += dt * vx[i];
    y[i] += dt * vy[i];
  }
}

WETSIM_CLONES void verlet_close(std::size_t n, double h, double dt, const double* __restrict im,
                                const double* __restrict g, double* __restrict gy,
                                const double* __restrict fx, double* __restrict fy,
                                double* __restrict vx, double* __restrict vy,
                                double* __restrict work) {
  for (std::size_t i = 0; i < n; ++i) {
    work[i] = 0.5 * (gy[i] + g[i]) * dt * vy[i];  // vy is v_half here
    gy[i] = g[i];
    const double fyi = fy[i] + g[i];
    fy[i] = fyi;
    vx[i] += h * fx[i] * im[i];
    vy[i] += h * fyi * im[i];
  }
}

WETSIM_CLONES void verlet_close_drag(std::size_t n, double h, double dt, double b,
                                     const double* __restrict im, const double* __restrict g,
                                     double* __restrict gy, const double* __restrict fx,
                                     double* __restrict fy, double* __restrict vx,
                                     double* __restrict vy, double* __restrict work,
                                     double* __restrict drag_work) {
  for (std::size_t i = 0; i < n; ++i) {
    work[i] = 0.5 * (gy[i] + g[i]) * dt * vy[i];
    gy[i] = g[i];
    const double fyi = fy[i] + g[i];
    fy[i] = fyi;
    drag_work[i] = b * (vx[i] * vx[i] + vy[i] * vy[i]) * dt;
    const double den = 1.0 / (1.0 + h * b * im[i]);
    vx[i] = (vx[i] + h * fx[i] * im[i]) * den;
    vy[i] = (vy[i] + h * fyi * im[i]) * den;
  }
}

}  // namespace wetsim
