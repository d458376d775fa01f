#include "report/verified_points.h"

#include <fmt/format.h>

#include <map>
#include <set>

#include "common/result_row.h"
#include "report/verify.h"

namespace wetsweep {

namespace {

// A done run whose folder and stored row are as they were at ingest (its stamp: the files'
// sizes and times, and a checksum of the row): what a full verification would find again,
// known without reading the folder or parsing the row.
bool unchanged_since_ingest(const wetstore::RunResult& res, const std::filesystem::path& dir) {
  return !res.files_stamp.empty() && res.files_stamp == result_stamp(res, dir);
}

}  // namespace

ReportedPoints reported_points(const wetstore::Store& store, std::int64_t study_id,
                               const std::string& wetsim) {
  ReportedPoints out;
  const std::filesystem::path root = store.runs_folder();
  std::map<std::string, wetstore::RunResult> results;
  for (auto& res : store.results(study_id)) results[res.run_id] = std::move(res);
  for (const auto& r : store.runs(study_id)) {
    if (r.state != wetstore::RunState::kDone) continue;  // only done runs give numbers
    const auto res = results.find(r.run_id);
    if (res != results.end() && unchanged_since_ingest(res->second, root / r.run_id)) continue;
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
