// run.h5: time series, per-step averages and profiles, and snapshots in the H5MD layout.
// Crash safety: run.h5 is never modified in place. Each write copies it to run.h5.tmp,
// appends there, flushes, fsyncs and renames over run.h5, so a crash at any instant leaves
// either the old or the new file. Resume cuts the datasets back to the counts recorded in
// the checkpoint, so the file then holds exactly the rows an uninterrupted run would hold.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "output_rows.h"

namespace wetsim {

class H5Error : public std::runtime_error {  // message names the file and the reason
 public:
  using std::runtime_error::runtime_error;
};

struct RunFileHeader {  // written once at creation; time independent
  double L = 0;
  std::vector<double> radius;         // by id
  std::vector<std::int32_t> species;  // by id: 0 small, 1 large
  std::vector<double> bin_centres;    // x of each column bin
  std::string spec_json;              // canonical spec, stored as an attribute
};

// Creates a fresh run.h5 (atomically) with empty extendible datasets.
void h5_create_run_file(const std::string& path, const RunFileHeader& header);

// Appends the buffered rows (atomically, as above) and returns the new counts.
RowCounts h5_append(const std::string& path, const OutputBuffer& rows, const RowCounts& before);

// Cuts every dataset back to `counts` (atomically). Throws H5Error if the file holds fewer.
void h5_truncate(const std::string& path, const RowCounts& counts);

// A longer run's run.h5 from a shorter one's (wetsim run --continue-from): `source` cut back
// to `counts`, its spec attribute replaced by `spec_json`, written to `path` atomically.
void h5_continue_run_file(const std::string& source, const std::string& path,
                          const RowCounts& counts, const std::string& spec_json);

// Reads the counts actually present.
RowCounts h5_counts(const std::string& path);

// For starting a run from another run's snapshot (preparation protocol "snapshot").
struct StoredSnapshot {
  RunFileHeader header;  // L, radius, species (spec_json and bin_centres as stored)
  SnapshotFrame frame;
};
StoredSnapshot h5_read_snapshot(const std::string& path, std::int64_t frame /* -1 = last */);

}  // namespace wetsim
