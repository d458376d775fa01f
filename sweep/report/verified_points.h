// The state points a report may show: a study's done runs are checked first (verify.h), and a
// run whose folder fails is withheld, with the bisection chains it is a trial of; the points
// are then computed without them. `results`, `collapse` and `plot` all report through this,
// so no number they print comes from a file that does not verify. A run whose folder's files
// have the stamp they had at ingest (names, sizes, modification times), and whose stored
// copy of result.json still verifies and gives its stored columns, is not read again:
// `verify` reads every byte.
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "run_store.h"

namespace wetsweep {

struct ReportedPoints {
  std::vector<wetstore::PointSummary> points;
  std::map<std::string, std::string> withheld;  // run id -> why its files fail
};

ReportedPoints reported_points(const wetstore::Store& store, std::int64_t study_id,
                               const std::string& wetsim);

// "results withheld N runs whose files fail verification:" and one line per run.
void print_withheld(const std::string& study, const std::map<std::string, std::string>& withheld,
                    std::ostream& out);

}  // namespace wetsweep
