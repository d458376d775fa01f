// A bridge formed or ruptured in one force evaluation: which pair, and the surface separation
// s = r - R_i - R_j at which the pair loop saw it (after the step, so past the event). The
// integrator places the event inside the step from these (integrate/exact_bridge_events.h).
#pragma once

#include <cstdint>
#include <vector>

namespace wetsim {

struct BridgeEvent {
  std::int32_t i, j;  // memory indices, i the row
  std::uint8_t kind;  // pair kind (DiskSpecies::pair_by_index)
  bool ruptured;      // false: formed
  double s;           // surface separation the loop decided on
};

using BridgeEvents = std::vector<BridgeEvent>;

}  // namespace wetsim
