#include "report/studies_list.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <set>

#include "common/store_access.h"

namespace wetsweep {

int print_studies(const std::string& db, bool as_json, std::ostream& out) {
  const auto store = open_existing(db);
  const std::vector<std::string> names = studies_or_throw(*store, std::nullopt);
  nlohmann::json all = nlohmann::json::array();
  if (!as_json) {
    out << fmt::format("{:<28} {:<16} {:<7} {:>6} {:>6} {:>6} {:>8} {:>6} {:>6}\n", "study",
                       "measurement", "backend", "points", "runs", "done", "running", "wait",
                       "failed");
  }
  using wetstore::RunState;
  for (const std::string& name : names) {
    const std::int64_t id = *store->study_id(name);
    const auto c = store->counts(id);
    const auto def = nlohmann::json::parse(store->study_definition(name), nullptr, false);
    const std::string measurement =
        def.is_object() ? def.value("measurement", std::string("?")) : "?";
    std::set<std::string> points;
    int runs = 0;
    for (const auto& r : store->runs(id)) {
      points.insert(r.point_json);
      ++runs;
    }
    const int waiting = c.at(RunState::kPending) + c.at(RunState::kInterrupted);
    const std::string backend = store->study_backend(id).first;
    if (as_json) {
      all.push_back({{"study", name},
                     {"measurement", measurement},
                     {"backend", backend},
                     {"points", points.size()},
                     {"runs", runs},
                     {"done", c.at(RunState::kDone)},
                     {"running", c.at(RunState::kRunning)},
                     {"waiting", waiting},
                     {"failed", c.at(RunState::kFailed)}});
    } else {
      out << fmt::format("{:<28} {:<16} {:<7} {:>6} {:>6} {:>6} {:>8} {:>6} {:>6}\n", name,
                         measurement, backend, points.size(), runs, c.at(RunState::kDone),
                         c.at(RunState::kRunning), waiting, c.at(RunState::kFailed));
    }
  }
  if (as_json) out << all.dump(2) << "\n";
  return 0;
}

}  // namespace wetsweep
