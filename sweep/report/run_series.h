// `wetsweep series RUN [--steps]`: one run's time series (or forcing steps) as CSV, from its
// run.h5, which wetsim reads (`wetsim series`): the driver links no HDF5 and reads no run
// file itself. RUN is a run id or the first digits of one, as the log and `status` print it.
#pragma once

#include <ostream>
#include <string>

namespace wetsweep {

int print_run_series(const std::string& db, const std::string& run, bool steps,
                     const std::string& wetsim, std::ostream& out);

}  // namespace wetsweep
