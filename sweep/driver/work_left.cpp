#include "driver/work_left.h"

#include <fmt/format.h>

#include <sstream>

#include "driver/command.h"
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

std::optional<Speed> benchmark_speed(const std::string& wetsim) {
  const CommandOutput o = run_command({wetsim, "bench", "--L", "18", "--particle-steps", "2e7"}, 120);
  if (!o.ok()) return std::nullopt;
  std::istringstream lines(o.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("capillary", 0) != 0) continue;
    const std::string last = line.substr(line.find_last_of(' ') + 1);
    try {
      const double v = std::stod(last);
      if (v > 0) return Speed{v, "measured now by wetsim bench (L = 18, 280 disks, one worker)"};
    } catch (const std::exception&) {
    }
  }
  return std::nullopt;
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
