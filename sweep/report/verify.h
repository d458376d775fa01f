// `wetsweep verify [STUDY]`: every run folder of a study (or of all) checked against the store.
// wetsim checks its own files (`wetsim inspect DIR`: the checkpoints' checksums, spec.json,
// run.h5, result.json); the driver adds what only the store knows: that a done run's
// result.json is the one it ingested, that the folder's spec is the run's (its id), and that a
// run the store has begun has a folder at all. Prints one line per run that fails and a
// summary; exits 0 if every run verified, 1 if not.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "run_store.h"

namespace wetsweep {

// What is wrong with one run's folder, each problem naming its file; "" if nothing.
std::string run_folder_problem(const wetstore::Store& store, const wetstore::RunRecord& run,
                               const std::filesystem::path& dir, const std::string& wetsim);

// Whether the store's columns of a result (outcome, F_s, F_f) are those of `result`, a
// result.json (the file, or the store's copy of it).
bool stored_columns_match(const wetstore::RunResult& stored, const nlohmann::json& result);

int verify_runs(const std::string& db, const std::optional<std::string>& study,
                const std::string& wetsim, std::ostream& out);

}  // namespace wetsweep
