// The archive room's file housekeeping. What an archive or restore killed mid-way leaves: files or folders named PREFIX.PID (the
// archive's FILE.tmp.PID and FILE.stage.PID, restore's RUNS/.restore.PID). The next one removes
// those of processes that are gone, so that repeated saves to one path never pile them up.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace wetsweep {

// Removes every entry of `dir` named P + PID for a P of `prefixes` whose PID is no live process.
void remove_dead_leftovers(const std::filesystem::path& dir, const std::vector<std::string>& prefixes);

// A scratch folder for this process beside the store `db`, ".<db name>.<what>.PID": where an
// archive or a restore keeps its SQLite snapshot. Beside the store because the store is on a
// local disk (Store::open refuses a network file system), where the archive file or the run
// folders (home, shared scratch) may not be; leftovers of dead processes removed first.
std::filesystem::path store_scratch(const std::filesystem::path& db, const std::string& what);

// fsync of a folder, so that a rename into it (the archive, a restored run folder) survives a
// crash; best effort (a file system that cannot sync a folder has nothing to lose here).
void sync_folder(const std::filesystem::path& dir);

}  // namespace wetsweep
