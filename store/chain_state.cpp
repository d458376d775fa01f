// Chain states are stored by name, as run states are (run_state.cpp): the CHECK of
// bisection_chains (schema v3) lists the same three, so the names here must not change.
#include <fmt/format.h>

#include "run_store.h"

namespace wetstore {

const char* to_string(ChainState s) {
  switch (s) {
    case ChainState::kOpen:
      return "open";
    case ChainState::kClosed:
      return "closed";
    case ChainState::kFailed:
      return "failed";
  }
  throw StoreError(fmt::format("chain state {} is not one of the three", static_cast<int>(s)));
}

ChainState chain_state_from(std::string_view s) {
  for (ChainState state : {ChainState::kOpen, ChainState::kClosed, ChainState::kFailed}) {
    if (s == to_string(state)) return state;
  }
  throw StoreError(
      fmt::format("unknown bisection chain state \"{}\" (expected open, closed or failed)", s));
}

}  // namespace wetstore
