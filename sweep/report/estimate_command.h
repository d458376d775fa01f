// `wetsweep estimate TRIALS.csv...`: the threshold model of each state point over the trials
// of the given files (trials_csv.h; `results --trials` writes them), pooled, as `results`
// prints it for one study: trials of one packing from several studies or stores, or from
// another code, make one estimate. Exit 0, or 2 when a file cannot be read or is malformed
// (the message names the file, the line and the field).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "report/reports.h"

namespace wetsweep {

int print_estimate(const std::vector<std::string>& files, Format format, std::ostream& out,
                   std::ostream& err);

}  // namespace wetsweep
