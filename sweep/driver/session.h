// One driver session: the queue of a store's unfinished runs (costliest first), worker slots,
// retries, ingest, and the adaptive plans advanced as their runs end. launch and resume
// (driver.cpp) set a session up; it runs until every run is done or a stop is asked for.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "driver/driver_options.h"
#include "driver/executor.h"
#include "plans/adaptive_plan.h"
#include "run_store.h"

namespace wetsweep {

// SIGINT and SIGTERM ask the session to stop: the workers checkpoint, the session returns 75.
void install_stop_handlers();
bool stop_requested();  // a SIGINT or SIGTERM came

// run_session's answer after a single pass that left runs in flight or queued.
inline constexpr int kSessionInProgress = -1;

// Runs the unfinished runs of `studies` on `executor` until done (0), some failed (1) or
// stopped (75). With `once`, makes one pass instead: books the workers that ended, advances
// the plans, starts what is ready, and returns (kSessionInProgress if work remains).
int run_session(wetstore::Store& store, const DriverOptions& opt, std::vector<std::int64_t> studies,
                int max_attempts, std::vector<std::unique_ptr<AdaptivePlan>> plans,
                std::unique_ptr<Executor> executor, bool once);

}  // namespace wetsweep
