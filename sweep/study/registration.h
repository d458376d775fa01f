// Putting planned runs into the store: one RunRecord per PlannedRun, inserted once (ids are
// content hashes, so a second registration adds nothing) and linked to the study.
#pragma once

#include <cstdint>
#include <vector>

#include "run_store.h"
#include "study/spec_oracle.h"

namespace wetsweep {

wetstore::RunRecord run_record(const PlannedRun& p);
// Returns how many of the runs were new to the store. One transaction.
int register_runs(wetstore::Store& store, std::int64_t study, const std::vector<PlannedRun>& runs);

}  // namespace wetsweep
