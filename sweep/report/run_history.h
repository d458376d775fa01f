// `wetsweep history RUN [--json]`: every attempt of one run (schema 9): where it ran (local
// pid or Slurm job, host), when it started and ended, how its end was booked, the exit code,
// why, and the checkpoint step it reached. RUN is a run id or its first digits.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "run_store.h"

namespace wetsweep {

int print_history(const std::string& db, const std::string& run, bool as_json, std::ostream& out);
nlohmann::json attempts_json(const std::vector<wetstore::Attempt>& attempts);

}  // namespace wetsweep
