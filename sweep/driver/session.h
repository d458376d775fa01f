// One driver session: the queue of a store's unfinished runs (costliest first), worker slots,
// retries, ingest, and the adaptive plans advanced as their runs end. launch and resume
// (driver.cpp) set a session up; it runs until every run is done or a stop is asked for.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "driver/driver.h"
#include "plans/adaptive_plan.h"
#include "run_store.h"

namespace wetsweep {

// SIGINT and SIGTERM ask the session to stop: the workers checkpoint, the session returns 75.
void install_stop_handlers();

// Runs the unfinished runs of `studies` until done (0), some failed (1) or stopped (75).
int run_session(wetstore::Store& store, const DriverOptions& opt, std::vector<std::int64_t> studies,
                int max_attempts, std::vector<std::unique_ptr<AdaptivePlan>> plans);

}  // namespace wetsweep
