// result.json, the small file the driver ingests (contract: docs/architecture.md, "The worker
// contract"), written last and atomically: its presence means the run folder is complete.
// Its last member is its checksum (contract/result_checksum.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "contract/result_document.h"
#include "engine/engine.h"

namespace wetsim {

// `build` is what made this session (session_build below), recorded as the result's "build".
nlohmann::json result_json(const Engine& e, const std::string& spec_hash_hex,
                           const wetcontract::BuildRecord& build);
nlohmann::json failure_json(const Engine& e, const std::string& spec_hash_hex,
                            const std::string& error, int exit_code,
                            const wetcontract::BuildRecord& build);

// The tool's build completed with what this engine runs: its pair kernel ("half", or "full-"
// and the lanes the CPU gave the full-list kernel) and this host's name.
wetcontract::BuildRecord session_build(const Engine& e, wetcontract::BuildRecord tool);

}  // namespace wetsim
