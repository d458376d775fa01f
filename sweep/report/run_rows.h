// One row per run of a study, from the store and each run's stored result.json: what a
// physicist loads into pandas (`results STUDY --runs-table`, CSV or --json), and the
// fixed-force summary per point that `results` prints for runs that end at one force
// (arrested / fluid / undetermined, <Delta v_y> +- se, median arrest time).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "contract/build_record.h"
#include "run_store.h"

namespace wetsweep {

struct RunRow {
  wetstore::RunRecord run;
  std::string withheld;  // why its files fail verification; then no numbers
  std::optional<std::string> outcome;
  std::optional<double> F_e, dvy, arrest_time;  // of its last step, if that is a fixed force
  std::optional<wetstore::CriticalValue> F_s, F_f;
  std::optional<double> phi_actual, dt;
  std::optional<std::int64_t> n_disks;
  std::optional<wetcontract::BuildRecord> build;  // what made its last session (result.json)
};

std::vector<RunRow> run_rows(const std::vector<wetstore::RunRecord>& runs,
                             const std::map<std::string, wetstore::RunResult>& results,
                             const std::map<std::string, std::string>& withheld);

void print_runs_csv(const std::vector<RunRow>& rows, std::ostream& out);
// With `store`: each run's attempts too ("history", as `wetsweep history`).
nlohmann::json runs_table_json(const std::vector<RunRow>& rows,
                               const wetstore::Store* store = nullptr);

// Per point (its label), over the runs that end at a fixed force and are no bisection trial:
// the counts by outcome, <Delta v_y> mean and standard error (null for fewer than two), the
// median arrest time of the arrested ones, and the forces they ran at.
std::map<std::string, nlohmann::json> fixed_force_points(const std::vector<RunRow>& rows,
                                                         const std::set<std::string>& trials);

}  // namespace wetsweep
