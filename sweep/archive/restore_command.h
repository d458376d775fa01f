// `wetsweep restore FILE [--db D] [--runs R]`: an archive's studies into a store, their run
// folders under R (default: beside the store, or where the store keeps them), then `resume`
// goes on. Three steps, nothing written before the first has passed:
//   1. verify: every entry's name, type, size and SHA-256 against the manifest, the versions
//      against this build's (a damaged or truncated archive: ArchiveError naming the entry);
//   2. check: the archive's studies and runs against what the target holds already (same
//      name with another definition, a run at another stage or with other bytes: a
//      RestoreConflict naming it; identical runs are skipped);
//   3. place: the files staged under R/.restore.PID (checked again as they stream), each run
//      folder renamed into place, the rows imported in one transaction (an older store schema
//      migrated on the way). A failure (a full disk) removes what this restore placed, and the
//      transaction leaves the store as it was (a store it created is removed).
#pragma once

#include <ostream>
#include <string>

namespace wetsweep {

struct RestoreOptions {
  std::string archive;
  std::string db;
  std::string runs_folder;  // "" : the store's (beside it unless it keeps another)
};

int restore_archive(const RestoreOptions& o, std::ostream& out);

}  // namespace wetsweep
