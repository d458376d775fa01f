// Run states are stored by name (the CHECK in the schema lists the same five), so that the
// database reads well in the sqlite3 shell and survives a reordering of the enum.
#include <fmt/format.h>

#include "run_store.h"

namespace wetstore {

const char* to_string(RunState s) {
  switch (s) {
    case RunState::kPending:
      return "pending";
    case RunState::kRunning:
      return "running";
    case RunState::kInterrupted:
      return "interrupted";
    case RunState::kDone:
      return "done";
    case RunState::kFailed:
      return "failed";
  }
  throw StoreError(fmt::format("run state {} is not one of the five", static_cast<int>(s)));
}

RunState run_state_from(std::string_view s) {
  for (RunState state : {RunState::kPending, RunState::kRunning, RunState::kInterrupted,
                         RunState::kDone, RunState::kFailed}) {
    if (s == to_string(state)) return state;
  }
  throw StoreError(fmt::format(
      "unknown run state \"{}\" (expected pending, running, interrupted, done or failed)", s));
}

}  // namespace wetstore
