#include "report/verify.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "common/child_process.h"
#include "common/result_row.h"
#include "common/store_access.h"
#include "contract/run_folder_files.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetstore::RunState;

// The columns reports read (outcome, F_s, F_f): the store's against those of the file's row.
bool same_numbers(const wetstore::RunResult& a, const wetstore::RunResult& b) {
  const auto same = [](const std::optional<wetstore::CriticalValue>& x,
                       const std::optional<wetstore::CriticalValue>& y) {
    return x.has_value() == y.has_value() &&
           (!x || (x->estimate == y->estimate && x->low == y->low && x->high == y->high));
  };
  return a.outcome == b.outcome && same(a.F_s, b.F_s) && same(a.F_f, b.F_f);
}

// The store's row for the file; nothing where the file is not a result.json this build reads.
std::optional<wetstore::RunResult> file_row(const std::string& run_id, const json& file) {
  try {
    return result_row(run_id, wetcontract::read_result(file, wetcontract::kResultFile), file);
  } catch (const wetcontract::DocumentError&) {
    return std::nullopt;
  }
}

}  // namespace

bool stored_columns_match(const wetstore::RunResult& stored, const json& result) {
  const auto row = file_row(stored.run_id, result);
  return row && same_numbers(stored, *row);
}

std::string run_folder_problem(const wetstore::Store& store, const wetstore::RunRecord& r,
                               const fs::path& dir, const std::string& wetsim) {
  using namespace wetcontract;
  if (!fs::exists(dir)) {
    return r.state == RunState::kPending ? "" : fmt::format("{}: no run folder", dir.string());
  }
  std::vector<std::string> problems;
  // A run that has not ended is checked for what it holds; a done one must be complete.
  std::vector<std::string> inspect = {wetsim, "inspect", dir.string()};
  if (r.state != RunState::kDone) inspect.push_back("--partial");
  const CommandOutput o = run_command(inspect, 600);
  if (o.status != 0) {
    // wetsim names each file and what failed; its OK lines are left out.
    std::istringstream lines(o.out + o.err);
    for (std::string line; std::getline(lines, line);) {
      if (line.empty() || line[0] == ' ' || line.find(": OK") != std::string::npos) continue;
      problems.push_back(line);
    }
    if (problems.empty()) problems.push_back(o.failure("wetsim inspect " + dir.string()));
  }
  // A spec.json that parses, of another run (inspect says whose it is).
  const std::string spec_ok = (dir / kSpecFile).string() + ": OK, run id ";
  if (o.out.find(spec_ok) != std::string::npos && o.out.find(spec_ok + r.run_id) == std::string::npos) {
    problems.push_back(
        fmt::format("{}: the spec is not run {}'s", (dir / kSpecFile).string(), r.run_id));
  }
  // The store's copy of the spec (what a resume would run) and the state point it files the
  // run under, against the folder's spec.json.
  if (fs::exists(dir / kSpecFile)) {
    std::ifstream in(dir / kSpecFile);
    const json spec = json::parse(in, nullptr, false);
    const json model = spec.is_object() ? spec.value("model", json::object()) : json::object();
    const wetstore::StatePoint& sp = r.state_point;
    const json registered = json::parse(r.spec_json, nullptr, false);
    // !(a == b): nlohmann's != is false whenever one side is discarded (unparsable).
    if (!spec.is_discarded() &&
        (registered.is_discarded() || !(spec == registered) ||
         model.value("phi", sp.phi) != sp.phi || model.value("epsilon", sp.epsilon) != sp.epsilon ||
         model.value("L", sp.L) != sp.L)) {
      problems.push_back(fmt::format("{}: not the spec the store registered for run {}",
                                     (dir / kSpecFile).string(), r.run_id));
    }
  }
  if (r.state == RunState::kDone) {
    const auto stored = store.result(r.run_id);
    std::ifstream in(dir / kResultFile);
    const json file = json::parse(in, nullptr, false);
    if (!fs::exists(dir / kResultFile)) {
      problems.push_back(
          fmt::format("{}: missing, though the run is done", (dir / kResultFile).string()));
    } else if (const json copy = stored ? json::parse(stored->result_json, nullptr, false) : json();
               !stored || file.is_discarded() || copy.is_discarded() || !(file == copy) ||
               !stored_columns_match(*stored, file)) {
      problems.push_back(
          fmt::format("{}: not the result the store ingested", (dir / kResultFile).string()));
    }
  }
  std::string all;
  for (const std::string& p : problems) all += (all.empty() ? "" : "; ") + p;
  return all;
}

int verify_runs(const std::string& db, const std::optional<std::string>& study,
                const std::string& wetsim, std::ostream& out) {
  auto store = open_existing(db);
  // The file itself first: a damaged page may hold no run this command reads.
  const std::vector<std::string> damage = store->integrity_problems();
  for (std::size_t i = 0; i < damage.size() && i < 10; ++i)
    out << fmt::format("FAILED store {}: PRAGMA integrity_check: {}\n", store->path(), damage[i]);
  const fs::path root = store->runs_folder();
  std::set<std::string> seen;  // a run two studies share is checked once
  int checked = 0, failed = 0;
  for (const std::string& name : store->study_names()) {
    if (study && name != *study) continue;
    for (const auto& r : store->runs(study_or_throw(*store, name))) {
      if (!seen.insert(r.run_id).second) continue;
      ++checked;
      const std::string why = run_folder_problem(*store, r, root / r.run_id, wetsim);
      if (why.empty()) continue;
      ++failed;
      out << fmt::format("FAILED {} ({}, study {}): {}\n", r.run_id, wetstore::to_string(r.state),
                         name, why);
    }
  }
  if (study) study_or_throw(*store, *study);  // an unknown name is an error, not "0 runs"
  out << fmt::format("verify: {} runs checked against {}: {} verified, {} failed\n", checked,
                     store->path(), checked - failed, failed);
  if (!damage.empty())
    out << fmt::format("verify: {} is damaged ({} problems found by PRAGMA integrity_check)\n",
                       store->path(), damage.size());
  return failed == 0 && damage.empty() ? 0 : 1;
}

}  // namespace wetsweep
