// Taking a finished run folder into the store: result.json is read, checked and stored with
// the run's state in one transaction. Workers never write the store; this is the only path
// by which their results reach it.
#pragma once

#include <filesystem>
#include <string>

#include "run_store.h"

namespace wetsweep {

double now_unix();
bool has_checkpoint(const std::filesystem::path& dir);
std::string log_tail(const std::filesystem::path& log, std::size_t max_chars = 600);
void ingest(wetstore::Store& store, const wetstore::RunRecord& run,
            const std::filesystem::path& dir);

}  // namespace wetsweep
