// run.h5: time series, per-step averages and profiles, and snapshots in the H5MD layout.
// Crash safety: run.h5 is created whole (run.h5.tmp, fsync, rename) and then appended to in
// place as an HDF5 SWMR writer, which keeps the file readable at every instant; each append
// is fsynced before the checkpoint that counts its rows is written. A crash can thus leave
// more rows than the newest checkpoint counts, never fewer, and resume cuts the datasets back
// to the checkpoint's counts, so the file then holds exactly the rows an uninterrupted run
// would hold. An append costs the rows it writes, not the file's length. Files written before
// this scheme (the older HDF5 format) are still changed by copy and rename.
// Self-description: every group and dataset carries `unit` and `description` attributes,
// integer codes a `codes` attribute, the root `dt_used` and `n_disks` (h5_run_file.cpp, where
// each dataset is declared). Nothing here reads them, so files written before them resume.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/h5_error.h"
#include "state/output_rows.h"

namespace wetsim {

// Creates a fresh run.h5 (atomically) with empty extendible datasets.
void h5_create_run_file(const std::string& path, const RunFileHeader& header);

// Appends the buffered rows (in place, as above) and returns the new counts. kByCopy is the
// scheme before in-place appends (copy, append, fsync, rename), kept for `wetsim bench
// checkpoint` to measure beside it.
enum class AppendWay { kInPlace, kByCopy };
RowCounts h5_append(const std::string& path, const OutputBuffer& rows, const RowCounts& before,
                    AppendWay way = AppendWay::kInPlace);

// Cuts every dataset back to `counts` (in place). Throws H5Error if the file holds fewer.
void h5_truncate(const std::string& path, const RowCounts& counts);

// A longer run's run.h5 from a shorter one's (wetsim run --continue-from): `source` cut back
// to `counts`, its spec attribute replaced by `spec_json`, written to `path` atomically.
void h5_continue_run_file(const std::string& source, const std::string& path,
                          const RowCounts& counts, const std::string& spec_json);

// A copy of `source` without its snapshot frames (and their bridge lists): the same header,
// attributes, time series, steps and profiles, value for value, in a new file at `dest`
// (atomically). For small archives of finished runs (wetsweep archive --without-snapshots,
// through wetsim strip): a fresh file, since shrinking datasets in place frees no space.
void h5_copy_without_snapshots(const std::string& source, const std::string& dest);

// Reads every value of every dataset (so that each chunk's checksum is verified) and returns
// the counts; H5Error names the dataset that fails.
RowCounts h5_verify(const std::string& path);

// Reads the counts actually present.
RowCounts h5_counts(const std::string& path);

// One table of run.h5 as columns: the time series (one row per output.series_every) or the
// forcing steps (one row per step), each column with its name and unit as the file
// describes it, for `wetsim series`.
struct RunTable {
  std::vector<std::string> names, units;
  std::vector<std::vector<double>> columns;  // columns[c][row]
};
RunTable h5_read_table(const std::string& path, bool steps);

StoredSnapshot h5_read_snapshot(const std::string& path, std::int64_t frame /* -1 = last */);

// The snapshots of run.h5, one frame at a time with the file held open, so that an export of
// a long run never holds more than one frame (wetsim export). The constructor checks the
// layout as h5_counts does; every failure is an H5Error naming the file.
class SnapshotReader {
 public:
  explicit SnapshotReader(const std::string& path);
  ~SnapshotReader();
  SnapshotReader(const SnapshotReader&) = delete;
  SnapshotReader& operator=(const SnapshotReader&) = delete;
  const RunFileHeader& header() const;       // L, radius and species by id, spec_json
  const std::vector<std::int32_t>& ids() const;  // row k of a frame is disk ids()[k]
  std::int64_t frames() const;
  std::vector<double> times() const;         // of every frame (tau)
  SnapshotFrame frame(std::int64_t i) const;  // 0 <= i < frames()

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wetsim
