// run.h5: time series, per-step averages and profiles, and snapshots in the H5MD layout.
// Crash safety: run.h5 is never modified in place. Each write copies it to run.h5.tmp,
// appends there, flushes, fsyncs and renames over run.h5, so a crash at any instant leaves
// either the old or the new file. Resume cuts the datasets back to the counts recorded in
// the checkpoint, so the file then holds exactly the rows an uninterrupted run would hold.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/h5_error.h"
#include "state/output_rows.h"

namespace wetsim {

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

StoredSnapshot h5_read_snapshot(const std::string& path, std::int64_t frame /* -1 = last */);

}  // namespace wetsim
