#include "tools/bench.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>

#include "engine/engine.h"

namespace wetsim {
namespace {

struct Scene {
  std::string name;
  double L;
  bool capillary;
  int threads;
  std::string bridge_events;
  std::string kernel;  // a BenchOptions::pair_kernels entry
};

// "full-avx2" etc.: the full kernel held to those lanes (all give the same bits).
std::optional<PairKernelLanes> forced_lanes(const Scene& sc) {
  for (PairKernelLanes l :
       {PairKernelLanes::kScalar, PairKernelLanes::kAvx2, PairKernelLanes::kAvx512}) {
    if (sc.kernel == std::string("full-") + lanes_name(l)) return l;
  }
  return std::nullopt;
}

RunSpec scene_spec(const Scene& sc, const BenchOptions& opt, double duration) {
  RunSpec s;
  s.model.L = sc.L;
  s.model.capillary = sc.capillary;
  s.numerics.integrator = opt.integrator;
  s.numerics.threads = sc.threads;
  s.numerics.bridge_events = sc.bridge_events;
  s.numerics.pair_kernel = sc.kernel == "half" ? "half" : "full";
  s.numerics.skin = opt.skin;
  s.preparation.inflation_time = 20;
  s.preparation.relax_max_time = 500;
  ForcingStage f;
  f.schedule = "fixed";
  f.F_e = 0.01;
  f.duration = duration;
  s.forcing.stages = {f};
  s.output.sample_every = 0.05;
  return s;
}

}  // namespace

int bench(const BenchOptions& opt) {
  std::vector<Scene> scenes;
  for (int t : opt.threads) {
    for (double L : opt.sizes) {
      for (const std::string& ev : opt.bridge_events) {
        for (const std::string& k : opt.pair_kernels) {
          scenes.push_back({"capillary", L, true, t, ev, k});
        }
      }
    }
    for (double L : opt.sizes) {
      if (!opt.repulsion_only_all_sizes && L != 40) continue;
      for (const std::string& k : opt.pair_kernels) {
        scenes.push_back({"repulsion-only", L, false, t, "", k});
      }
    }
    if (!opt.repulsion_only_all_sizes &&
        std::find(opt.sizes.begin(), opt.sizes.end(), 40.0) == opt.sizes.end()) {
      for (const std::string& k : opt.pair_kernels) {
        scenes.push_back({"repulsion-only", 40, false, t, "", k});
      }
    }
  }
  std::cout << fmt::format("wetsim bench: integrator {}, warm-up {} tau\n", opt.integrator,
                           opt.warmup_tau);
  std::cout << fmt::format(
      "{:<15} {:>5} {:>6} {:>7} {:>6} {:>13} {:>9} {:>8} {:>9} {:>13} {:>16}\n", "scene", "L", "N",
      "threads", "events", "kernel", "steps", "wall_s", "bridges", "steps/rebuild",
      "particle-steps/s");
  for (const Scene& sc : scenes) {
    using Clock = std::chrono::steady_clock;
    const RunSpec probe_spec = scene_spec(sc, opt, 1);
    const int n = Engine::disk_count(probe_spec.model);
    Engine probe(probe_spec);
    const auto timed_steps = static_cast<std::uint64_t>(std::max(1000.0, opt.particle_steps / n));
    const double duration = opt.warmup_tau + 2.0 * static_cast<double>(timed_steps) * probe.dt();
    Engine e(scene_spec(sc, opt, duration));
    if (const auto lanes = forced_lanes(sc)) {
      if (!cpu_has_lanes(*lanes)) {
        std::cerr << fmt::format("wetsim bench: this CPU has no {} lanes\n", lanes_name(*lanes));
        return 2;
      }
      e.forces().set_lanes(*lanes);
    }
    e.initialise();
    const std::uint64_t warm = steps_for(opt.warmup_tau, e.dt());
    e.advance([&] {
      e.state().pending.clear();
      return e.state().phase == Phase::kForcing && e.state().forcing_step >= warm;
    });
    const std::uint64_t start_step = e.state().step;
    const std::uint64_t rebuilds_before = e.forces().rebuilds();
    const auto t0 = Clock::now();
    e.advance([&] {
      e.state().pending.clear();
      return e.state().step >= start_step + timed_steps;
    });
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    const std::uint64_t steps = e.state().step - start_step;
    const std::uint64_t rebuilds = e.forces().rebuilds() - rebuilds_before;
    std::cout << fmt::format(
        "{:<15} {:>5} {:>6} {:>7} {:>6} {:>13} {:>9} {:>8.2f} {:>9} {:>13.1f} "
        "{:>16.3e}\n",
        sc.name, sc.L, n, sc.threads, sc.capillary ? bridge_event_timing(probe_spec.numerics) : "-",
        sc.kernel == "half" ? std::string("half")
                            : fmt::format("full-{}", lanes_name(e.forces().lanes())),
        steps, wall, e.state().pairs.bridge_count(),
        static_cast<double>(steps) / std::max<std::uint64_t>(rebuilds, 1),
        static_cast<double>(steps) * n / wall);
  }
  return 0;
}

}  // namespace wetsim
