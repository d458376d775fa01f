// `wetsim bench`: particle-steps per second of the engine on the scenes of issue 2
// (capillary: phi = 0.7, eps = 0.01, F_e = 0.01, fluidized, a = 1/2; and repulsion-only),
// measured in memory after a warm-up, with no file output, for one or more thread counts
// (numerics.threads; each scene runs once per entry), bridge event timings and pair kernels.
// Prints a table.
#pragma once

#include <string>
#include <vector>

namespace wetsim {

struct BenchOptions {
  std::vector<double> sizes{18, 40, 120};
  std::string integrator = "verlet";
  double warmup_tau = 20;
  double particle_steps = 2e8;  // per scene, timed
  bool repulsion_only_all_sizes = false;
  std::vector<int> threads{1};
  double skin = 0.3;  // numerics.skin (the default of a run spec)
  // numerics.bridge_events of the capillary scenes, one row each ("" = the integrator's own),
  // so that "exact" and "step" are timed side by side in one run.
  std::vector<std::string> bridge_events{""};
  // numerics.pair_kernel of every scene, one row each: "half", "full" (the CPU's widest lanes)
  // or "full-avx2", "full-scalar" (the full kernel held to narrower lanes: the same bits).
  std::vector<std::string> pair_kernels{"half"};
};

int bench(const BenchOptions& opt);

}  // namespace wetsim
