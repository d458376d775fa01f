// The per-disk loops of velocity Verlet, as plain functions over restrict-qualified arrays:
// without `restrict` the compiler must assume that x, v and f overlap and emits one disk at a
// time; with it (and an AVX2 clone beside the baseline, chosen at load time) each loop runs
// four disks per instruction. Same operations in the same order as a scalar loop, so every
// clone gives the same bits.
#pragma once

#include <cstddef>

namespace wetsim {

// Half kick with the drag explicit, then drift: v += h (f - b v) / m, r += dt v.
void verlet_kick_drift(std::size_t n, double h, double dt, double b, const double* im,
                       const double* fx, const double* fy, double* vx, double* vy, double* x,
                       double* y);

// Closing half kick with the field g at the new positions (g = 0 where the field is off):
// work[i] = (gy_old + g) dt vy / 2 (trapezoid over the drift), gy = g, fy += g,
// v += h f / m.
void verlet_close(std::size_t n, double h, double dt, const double* im, const double* g, double* gy,
                  const double* fx, double* fy, double* vx, double* vy, double* work);

// The same with the drag b implicit in the closing kick, and its per-disk work b v^2 dt.
void verlet_close_drag(std::size_t n, double h, double dt, double b, const double* im,
                       const double* g, double* gy, const double* fx, double* fy, double* vx,
                       double* vy, double* work, double* drag_work);

}  // namespace wetsim
