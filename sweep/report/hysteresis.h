// The hysteresis width F_f - F_s of a state point, over the runs that measure both (a ramp down
// and up again, `F_s_F_f`): each run's own difference (the same packing), then their mean with
// its 95 % interval by Student's t over n - 1 degrees of freedom; one run gives the width alone,
// no interval.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_store.h"

namespace wetsweep {

// By point_json; points with no run measuring both are absent. Runs in `withheld` are left out.
std::map<std::string, nlohmann::json> hysteresis_points(
    const std::vector<wetstore::RunRecord>& runs,
    const std::map<std::string, wetstore::RunResult>& results,
    const std::map<std::string, std::string>& withheld);

}  // namespace wetsweep
