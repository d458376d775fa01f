// `wetsim bench`: particle-steps per second of the engine on the scenes of issue 2
// (capillary: phi = 0.7, eps = 0.01, F_e = 0.01, fluidized, a = 1/2; and repulsion-only),
// measured in memory after a warm-up, with no file output, for one or more thread counts
// (numerics.threads). Prints a table.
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
  double skin = 0.3;  // numerics.skin (the default of a run spec)  // numerics.threads; each scene
                      // runs once per entry
};

int bench(const BenchOptions& opt);

}  // namespace wetsim
