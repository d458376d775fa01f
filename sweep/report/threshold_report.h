// F_s per state point from the threshold model over all its protocol-I trials (bisection
// chains and design seeds alike; docs/estimating_Fs.md), for `wetsweep results`: the estimate
// at T_max with its 95 % interval, sigma, seeds and trials, F_s(T) at T_max/8 ... T_max, the
// not-converged mark, and the survival curve of each force.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "run_store.h"

namespace wetsweep {

// By point_json; empty for a study without chains. Withheld runs are left out.
std::map<std::string, nlohmann::json> threshold_points(
    const wetstore::Store& store, std::int64_t study_id,
    const std::map<std::string, std::string>& withheld);

// The table's section: one line per point, then F_s(T) per point.
void print_threshold_table(const std::map<std::string, nlohmann::json>& points, std::ostream& out);

}  // namespace wetsweep
