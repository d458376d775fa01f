// How the read-only commands (status, results, verify, ...) open a store and find a study:
// a missing store or an unknown study is an error naming it (and the studies there are).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "run_store.h"

namespace wetsweep {

std::unique_ptr<wetstore::Store> open_existing(const std::string& db);
std::int64_t study_or_throw(const wetstore::Store& s, const std::string& name);

}  // namespace wetsweep
