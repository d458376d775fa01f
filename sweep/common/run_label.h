// A run as a physicist names it in the driver's log, its progress line and `status`: its state
// point and seed, the other axes of its point, and the first 8 digits of its id to find its
// folder ("phi 0.7 eps 0.01 L 18 seed 2 (81ba295c)"), and what it found.
#pragma once

#include <string>

#include "run_store.h"

namespace wetsweep {

std::string run_label(const wetstore::RunRecord& r);
// "arrested at F_e = 0.0085, <Delta v_y> = 0.0012, after 340 tau", "fluid, F_s = ...": from the
// stored result.json; "" where it cannot be read.
std::string outcome_label(const wetstore::RunResult& r);

}  // namespace wetsweep
