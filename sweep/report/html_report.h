// `wetsweep report STUDY... --out DIR` and `report --all --out DIR`: one self-contained static
// HTML page per study (inline CSS, no server, nothing fetched; its figures beside it in
// DIR/<stem>_figures/, drawn by `plot`): the definition, progress and ETA, the results with
// their intervals, the figures, every run (point, seed, state, outcome, attempts, wall time,
// a link to its worker.log), the withheld runs with why, and the commands that reproduce it.
// `--all` adds DIR/index.html listing every study of the store.
//
// Every number a table shows also sits, with all its digits, in the cell's data-value
// attribute, so that a test (or a script) reads the page's values exactly.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace wetsweep {

struct ReportOptions {
  std::string db, out_dir, wetsim, figure_script;
  std::vector<std::string> studies;  // empty with all: every study of the store
  bool all = false;
  int workers = 1;  // for the ETA
};

// Prints the pages it writes; exit status as `results` (1 when runs are withheld).
int write_reports(const ReportOptions& opt, std::ostream& out);

}  // namespace wetsweep
