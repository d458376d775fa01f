// result.json, the small file the driver ingests (contract: docs/architecture.md, "The worker
// contract"), written last and atomically: its presence means the run folder is complete.
// Its last member is its checksum (contract/result_checksum.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "contract/result_document.h"
#include "engine/engine.h"

namespace wetsim {

nlohmann::json result_json(const Engine& e, const std::string& spec_hash_hex);
nlohmann::json failure_json(const Engine& e, const std::string& spec_hash_hex,
                            const std::string& error, int exit_code);

}  // namespace wetsim
