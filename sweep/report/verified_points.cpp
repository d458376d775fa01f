#include "report/verified_points.h"

#include <fmt/format.h>

#include <set>

#include "report/verify.h"

namespace wetsweep {

ReportedPoints reported_points(const wetstore::Store& store, std::int64_t study_id,
                               const std::string& wetsim) {
  ReportedPoints out;
  const std::filesystem::path root = store.runs_folder();
  for (const auto& r : store.runs(study_id)) {
    if (r.state != wetstore::RunState::kDone) continue;  // only done runs give numbers
    std::string why = run_folder_problem(store, r, root / r.run_id, wetsim);
    if (why.empty()) continue;
    out.withheld.emplace(r.run_id, std::move(why));
  }
  // Computed afresh from the verified rows, not read from the stored table: a damaged byte
  // there would pass every check above.
  std::set<std::string> ids;
  for (const auto& entry : out.withheld) ids.insert(entry.first);
  out.points = store.points_without(study_id, ids);
  return out;
}

void print_withheld(const std::string& study, const std::map<std::string, std::string>& withheld,
                    std::ostream& out) {
  if (withheld.empty()) return;
  out << fmt::format(
      "wetsweep: study {}: {} run(s) withheld from these results because their files fail "
      "verification (see wetsweep verify; a withheld bisection trial withholds its chain):\n",
      study, withheld.size());
  for (const auto& [id, why] : withheld) out << fmt::format("  withheld {}: {}\n", id, why);
}

}  // namespace wetsweep
