// Reading, validating and canonicalising run specifications (docs/architecture.md, "The worker
// contract"). A spec is validated completely: unknown keys, wrong types and values out of range
// raise SpecError naming the JSON path, the value and what is allowed.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "spec/run_spec.h"
#include "spec/spec_error.h"

namespace wetsim {

// Parses and validates; fills defaults. Throws SpecError.
RunSpec spec_from_json(const nlohmann::json& j);
RunSpec spec_from_file(const std::string& path);  // SpecError also for unreadable/malformed files

// Canonical form: every field present (defaults filled), keys sorted, fixed number formatting,
// "spec_version" inside. Equal specs give equal strings.
nlohmann::json spec_to_json(const RunSpec& spec);
std::string canonical_spec_string(const RunSpec& spec);

// The JSON Schema (draft 2020-12) of a spec, walked from the same field descriptions as the
// reader and the writer (schema_writer.h): `wetsim spec --schema`.
nlohmann::json spec_schema();

// 64-bit FNV-1a of the canonical string, as 16 lower-case hex digits for ids.
std::uint64_t spec_hash(const RunSpec& spec);
std::string spec_hash_hex(const RunSpec& spec);

}  // namespace wetsim
