#include "driver/work_left.h"

#include <fmt/format.h>

#include <algorithm>
#include <future>
#include <sstream>
#include <vector>

#include "common/child_process.h"
#include "driver/progress_view.h"

namespace wetsweep {

std::optional<Speed> measured_speed(const wetstore::Store& store,
                                    std::optional<std::int64_t> study) {
  const wetstore::Store::Throughput t = store.throughput(study);
  if (t.runs == 0) return std::nullopt;
  return Speed{t.particle_steps / t.wall_seconds,
               fmt::format("measured over {} finished run(s) of {}", t.runs,
                           study ? "this study" : "this store")};
}

namespace {

// One `wetsim bench` run's capillary speed (particle-steps/s), if it ran and printed one.
std::optional<double> bench_once(const std::string& wetsim) {
  const CommandOutput o = run_command({wetsim, "bench", "--L", "18", "--particle-steps", "2e7"}, 120);
  if (!o.ok()) return std::nullopt;
  std::istringstream lines(o.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("capillary", 0) != 0) continue;
    const std::string last = line.substr(line.find_last_of(' ') + 1);
    try {
      const double v = std::stod(last);
      if (v > 0) return v;
    } catch (const std::exception&) {
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Speed> benchmark_speed(const std::string& wetsim, int workers) {
  // As many benches at once as the launch would run workers (at most 8: enough to load the
  // cores they share), so that the speed is what each worker gets under this machine's load
  // now, its other work included, not what one process alone gets.
  const int n = std::clamp(workers, 1, 8);
  std::vector<std::future<std::optional<double>>> runs;
  for (int k = 0; k < n; ++k) runs.push_back(std::async(std::launch::async, bench_once, wetsim));
  double lo = 0, hi = 0;
  int got = 0;
  for (auto& r : runs) {
    const std::optional<double> v = r.get();
    if (!v) continue;
    lo = got ? std::min(lo, *v) : *v;
    hi = got ? std::max(hi, *v) : *v;
    ++got;
  }
  if (got == 0) return std::nullopt;
  Speed s{lo, fmt::format("{} wetsim bench{} run at once now, under this machine's current load "
                          "(L = 18, 280 disks)",
                          got, got > 1 ? "es" : "")};
  s.fastest = hi;
  return s;
}

double work_left(const wetstore::RunRecord& r, const std::filesystem::path& root) {
  if (r.state == wetstore::RunState::kDone || r.state == wetstore::RunState::kFailed) return 0;
  double done = 0;
  if (r.state != wetstore::RunState::kPending) {
    if (const auto p = read_progress(root / r.run_id)) done = p->fraction;
  }
  return r.cost * (1 - done);
}

}  // namespace wetsweep
