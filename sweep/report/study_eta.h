// A study as a whole for `status` and the report: the worker time its runs spent and, for what
// is left (driver/work_left.h), the worker time at the speed measured on its own finished runs
// (else the store's, else as its unfinished runs last ran) and the ETA on `workers` local
// workers. "worker time 12m spent; at most 34m left at 1.7e+07 particle-steps/s per worker
// (measured over ...): ETA at most 17m on 2 workers".
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "run_store.h"

namespace wetsweep {

std::string study_eta(const wetstore::Store& store, std::int64_t id,
                      const std::filesystem::path& root, int workers);
// Bisection, design and branch studies add runs as results come in.
bool is_adaptive(const wetstore::Store& store, std::int64_t id);

}  // namespace wetsweep
