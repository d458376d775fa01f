// What an archive or restore killed mid-way leaves: files or folders named PREFIX.PID (the
// archive's FILE.tmp.PID and FILE.stage.PID, restore's RUNS/.restore.PID). The next one removes
// those of processes that are gone, so that repeated saves to one path never pile them up.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace wetsweep {

// Removes every entry of `dir` named P + PID for a P of `prefixes` whose PID is no live process.
void remove_dead_leftovers(const std::filesystem::path& dir, const std::vector<std::string>& prefixes);

}  // namespace wetsweep
