// Runs the store says are running, found when a driver starts: their driver died (kill -9,
// reboot). A worker still alive on this host is asked to checkpoint and stop (SIGTERM; it
// exits 75), then the run is marked interrupted so the queue continues it from its
// checkpoint; one that finished meanwhile is ingested.
#pragma once

#include <filesystem>
#include <map>
#include <string>

#include "run_store.h"

namespace wetsweep {

// Runs in `watched` (an executor's jobs it took up again) are left alone.
void stop_orphans(wetstore::Store& store, const std::string& host,
                  const std::filesystem::path& root,
                  const std::map<std::string, wetstore::RunRecord>& watched);

}  // namespace wetsweep
