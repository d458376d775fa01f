// `wetsim bench accuracy`: error against cost over a ladder of time steps, for both
// integrators and both repulsion exponents (issue 5). Every rung starts from the same state
// (prepared once at the smallest step) so that the rungs differ only by dt:
//   - repulsion-only scenes at phi = 0.7 and 0.84 (no field, no drag: energy is conserved):
//     the energy error per tau, |E(T) - E(0)| / (E_kin(0) T), and the trajectory deviation at
//     t = 1 (RMS of the unwrapped positions) against the same start integrated with dt / 16;
//   - the capillary scene (phi = 0.7, eps = 0.01, F_e = 0.015, fluidized): the steady-state
//     <Delta v_y> over `average_tau` against the smallest rung's (with its standard error from
//     50-tau blocks: below it a difference is noise), the energy-balance residual over the
//     energy throughput, the trajectory deviation at t = 1, and wall seconds per tau.
// Prints a table and, per integrator and exponent, the largest dt whose <Delta v_y> is within
// 1 % of the smallest rung's; writes the rows as CSV when asked (studies/performance/accuracy_plot.py draws
// error against cost from it).
#pragma once

#include <string>
#include <vector>

namespace wetsim {

struct LadderOptions {
  double L = 18;
  std::vector<double> dts{1e-2, 5e-3, 2.5e-3, 1e-3, 5e-4, 2.5e-4};
  // Labels of ladder_verdict.h: verlet (exact events), verlet-step, gear5.
  std::vector<std::string> integrators{"verlet", "verlet-step", "gear5"};
  std::vector<double> exponents{0.5, 1.5};
  double energy_tau = 20;     // repulsion-only: length of the energy measurement
  double average_tau = 1000;  // capillary: length of the <Delta v_y> average
  double warmup_tau = 200;    // capillary: fluidizing before the common start state
  std::string csv;            // write the rows here ("" = no file)
};

int accuracy_ladder(const LadderOptions& opt);

}  // namespace wetsim
