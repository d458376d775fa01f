// Taking a finished run folder into the store: result.json is read, checked and stored with
// the run's state in one transaction. Workers never write the store; this is the only path
// by which their results reach it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "common/result_row.h"
#include "contract/result_document.h"
#include "run_store.h"

namespace wetsweep {

double now_unix();
bool has_checkpoint(const std::filesystem::path& dir);
// The step of the newest checkpoint in a run folder, from the checkpoint header of the file
// contract (magic "WETSIMCK", u32 version, u32 byte order, u64 spec hash, u64 step); 0 if none.
// The checksum is wetsim's to verify; this only reports progress.
std::int64_t checkpoint_step(const std::filesystem::path& dir);
std::string log_tail(const std::filesystem::path& log, std::size_t max_chars = 600);
void ingest(wetstore::Store& store, const wetstore::RunRecord& run,
            const std::filesystem::path& dir);
// What made the attempt that just ended (contract/build_record.h, as JSON text): result.json's
// record if the run ended, else progress.json's if that session wrote it (updated at or after
// `started_at`); "" where the worker reported none (an older build, a session that died first).
std::string attempt_build(const std::filesystem::path& dir, double started_at);

}  // namespace wetsweep
