// `wetsweep archive STUDY... --out FILE`: one file that holds all a study needs to go on
// elsewhere (archive_format.h says what is in it). The store's rows come from one read
// transaction (Store::snapshot_studies), so the archive is the state at one instant while a
// driver keeps running; every run folder is verified against that snapshot before it goes in
// (wetsim inspect and the store's checks, as `wetsweep verify`); an unfinished run's files are
// first copied aside until a copy is taken with no file changing under it, checkpoints before
// run.h5 (a checkpoint never counts rows its run.h5 lacks, and resume cuts back what it does
// not count). Written to FILE.tmp.PID, fsynced and renamed: a kill at any instant leaves no
// file under the final name.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace wetsweep {

struct ArchiveOptions {
  std::string db;
  std::vector<std::string> studies;
  std::string out;
  // Done runs' run.h5 without snapshot frames (wetsim strip) and without continuation state.
  bool without_snapshots = false;
  std::string wetsim;
  std::string version;  // wetsweep's, for the manifest
};

// 0, or throws (NotFound: exit 2; ArchiveError, StoreError: exit 4).
int write_archive(const ArchiveOptions& o, std::ostream& out);

}  // namespace wetsweep
