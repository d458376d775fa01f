// `wetsim formats`: the JSON Schemas of the documents of the worker contract (result.json,
// progress.json, the answers of `spec --batch`), walked from the same `fields` lists that
// their writer and their readers walk (contract/document_fields.h), for the generated
// reference (docs/reference/run_folder_documents.md).
#pragma once

#include <nlohmann/json.hpp>

namespace wetsim {

// {"result.json": schema, "progress.json": schema, "spec --batch": schema}
nlohmann::json document_schemas();

}  // namespace wetsim
