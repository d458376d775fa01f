// What the store keeps of a finished run's result.json: its row (outcome, F_s, F_f, speed, the
// file's JSON) and the stamp that lets a report trust it without reading it again. Both the
// driver's ingest and the reports' verification make them, so they live below both.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "contract/result_document.h"
#include "run_store.h"

namespace wetsweep {

// The store's row for a done run's result.json (outcome, F_s, F_f, speed, the file's JSON).
wetstore::RunResult result_row(const std::string& run_id, const wetcontract::ResultDocument& d,
                               const nlohmann::json& file);
// "spec.json 812 1703412345123456789;run.h5 ...;result.json ...": each file of a finished run
// folder with its size and modification time (ns), "name -" for one that is missing.
std::string folder_stamp(const std::filesystem::path& dir);
// What the store keeps as a result's stamp: its folder's stamp and the FNV-1a of the row itself
// (outcome, F_s, F_f and the stored result.json), so that a report can trust a result whose
// folder and row are both as they were at ingest without parsing anything.
std::string result_stamp(const wetstore::RunResult& row, const std::filesystem::path& dir);

}  // namespace wetsweep
