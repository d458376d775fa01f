// `wetsweep export RUN ...`: `wetsim export` of a run of the store (its folder found by the
// run id or its first digits), with the rest of the command line passed on as it is. The
// files are wetsim's (extended XYZ, LAMMPS dump, VTK, series CSV); the driver only finds the
// folder, so the formats are defined once, in the engine.
#pragma once

#include <string>
#include <vector>

namespace wetsweep {

int export_store_run(const std::string& db, const std::string& run,
                     const std::vector<std::string>& args, const std::string& wetsim);

}  // namespace wetsweep
