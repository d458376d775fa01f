// `wetsim series DIR|run.h5 [--steps]`: a run's time series (or its forcing steps) as CSV,
// for pandas and spreadsheets without h5py: a comment line with each column's unit, a header,
// one row per output.series_every (per step). Values print shortest round-trip; NaN as nan.
#pragma once

#include <ostream>
#include <string>

namespace wetsim {

// 0, or 4 with the file named when it cannot be read.
int print_series(const std::string& path, bool steps, std::ostream& out);

}  // namespace wetsim
