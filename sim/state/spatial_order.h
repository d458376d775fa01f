// Keeps disks that are close in space close in memory: a stable counting sort of the disks
// by cell (rows of cells along y, cells along x within a row). The pair loop then reads
// neighbours from nearby cache lines; at L = 120 (12 488 disks) this is worth a factor in
// speed. The permutation moves every per-disk array of the State together.
#pragma once

#include <vector>

#include "model/box.h"
#include "state/state.h"

namespace wetsim {

// Returns perm with new index k holding old disk perm[k]; positions must be wrapped.
std::vector<int> cell_order(const State& s, const Box& box, int cells_per_side);

// Applies perm to every per-disk array of s (not to the neighbour list: rebuild it).
void permute_disks(State& s, const std::vector<int>& perm);

}  // namespace wetsim
