#include "driver/work_left.h"

#include <fmt/format.h>

#include <map>
#include <sstream>

#include "driver/command.h"
#include "driver/progress_view.h"

namespace wetsweep {

std::optional<Speed> measured_speed(const wetstore::Store& store,
                                    std::optional<std::int64_t> study) {
  std::vector<std::int64_t> studies;
  if (study) {
    studies.push_back(*study);
  } else {
    for (const std::string& name : store.study_names()) studies.push_back(*store.study_id(name));
  }
  std::map<std::string, std::pair<double, double>> runs;  // id -> (particle-steps, seconds)
  for (const std::int64_t id : studies) {
    std::map<std::string, double> wall;
    for (const auto& r : store.runs(id, wetstore::RunState::kDone)) wall[r.run_id] = r.wall_seconds;
    for (const auto& res : store.results(id)) {
      const auto w = wall.find(res.run_id);
      if (w == wall.end() || !(w->second > 0) || !(res.particle_steps_per_second > 0)) continue;
      runs[res.run_id] = {res.particle_steps_per_second * w->second, w->second};
    }
  }
  if (runs.empty()) return std::nullopt;
  double steps = 0, seconds = 0;
  for (const auto& [id, r] : runs) {
    steps += r.first;
    seconds += r.second;
  }
  return Speed{steps / seconds, fmt::format("measured over {} finished run(s) of {}", runs.size(),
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
