// `wetsweep forget STUDY [--delete-runs]`: removes a study from the store, as a driver does
// (under the store's driver lock: the driver is the store's only writer). The runs no other
// study has go with it; their folders stay on disk unless --delete-runs, which first says how
// many and how large. A study with runs still running (local workers, Slurm jobs) is refused.
#pragma once

#include <ostream>
#include <string>

#include "driver/driver_options.h"

namespace wetsweep {

int forget(const std::string& study, bool delete_runs, const DriverOptions& opt,
           std::ostream& out);

}  // namespace wetsweep
