// How much work a study has left and how fast this machine does it, for `status`'s study-wide
// ETA and `launch --dry-run`: the particle-steps still to run (a run's N x planned steps, less
// what its progress.json says it has done), and the speed measured on the store's own finished
// runs (particle-steps over wall seconds) or, with none, by a short `wetsim bench`. Planned
// steps are an upper bound (early stops and ramps that stop at their transition end sooner),
// so every time here is "at most".
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "run_store.h"

namespace wetsweep {

struct Speed {
  double particle_steps_per_second = 0;  // per worker
  std::string source;                    // where it comes from, for the reader
  double fastest = 0;  // the fastest of the measurements, where several were taken (0: one)
};

// Over the finished runs of `study` (or of the whole store): total particle-steps over total
// wall seconds; nothing if none has a measured speed.
std::optional<Speed> measured_speed(const wetstore::Store& store,
                                    std::optional<std::int64_t> study);
// `wetsim bench` on this machine (the capillary scene at L = 18, about a second), `workers` of
// them at once (at most 8): the slowest as the speed, the fastest kept beside it; nothing if
// none can run or its table cannot be read.
std::optional<Speed> benchmark_speed(const std::string& wetsim, int workers);

// The particle-steps a run has left: its cost (N x planned steps) for one not started, less the
// part its progress.json reports done; 0 when done.
double work_left(const wetstore::RunRecord& r, const std::filesystem::path& root);

}  // namespace wetsweep
