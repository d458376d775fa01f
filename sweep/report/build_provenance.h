// What made the runs of a store (contract/build_record.h), read back for the reports: the
// build of an attempt (the store's JSON text) or of a result (its result.json's "build"), and
// the note `results` prints when a study's runs come from more than one build.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "contract/build_record.h"

namespace wetsweep {

// The record in a JSON text ("" or one that does not read as a record: none).
std::optional<wetcontract::BuildRecord> parse_build(const std::string& json_text);
// The "build" of a stored result.json's text (none for files written before it was recorded).
std::optional<wetcontract::BuildRecord> result_build(const std::string& result_json);
// "abc123def456 half": a short label for a table's column ("-" for none).
std::string build_cell(const std::optional<wetcontract::BuildRecord>& b);
// "" when every run has the same recorded build; else which builds made how many runs, those
// with none recorded counted apart ("the 12 runs were made by 2 builds: ... (8 runs); ...").
std::string builds_note(const std::vector<std::optional<wetcontract::BuildRecord>>& builds);

}  // namespace wetsweep
