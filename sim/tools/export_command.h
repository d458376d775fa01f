// `wetsim export RUN_DIR --format F... [--frames SPEC | --time T0:T1] [--out DIR]`: a run's
// snapshots in the formats other tools read (packing_writers.h), and its time series as CSV
// beside them (series.csv, as `wetsim series` prints it). The folder is built under a temporary
// name and renamed into place only when complete: a missing or damaged run.h5, a full disk or
// a bad selection leaves nothing partial behind (and an older export of the same name stays
// until the new one is whole). Exit 0, 2 (bad input: no run.h5, an unknown format, a selection
// that names no frame) or 4 (run.h5 unreadable or damaged, or the output cannot be written).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace wetsim {

struct ExportOptions {
  std::string run;                   // run folder or run.h5
  std::vector<std::string> formats;  // xyz, lammps, vtk, csv, all
  std::string frames = "all";
  std::string time_range;  // "": by --frames
  std::string out;         // "": RUN_DIR/export
};

inline const std::vector<std::string> kExportFormats = {"xyz", "lammps", "vtk", "csv", "all"};

int export_run(const ExportOptions& options, std::ostream& log);

}  // namespace wetsim
