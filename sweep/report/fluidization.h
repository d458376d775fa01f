// F_f per state point by the same threshold model as F_s (docs/estimating_Fs.md, "F_f"): each
// ramp up of an arrested packing brackets that packing's fluidization force between the last
// step it stayed arrested at and the first it flowed at, and those brackets are the model's
// data, one packing per seed. Branches of one parent (F_f_branches) are trials of one packing,
// so they never count as independent seeds; where they disagree the model fits the noise
// within a packing. One packing, complete or quasi-complete separation: no statistical
// interval, the hull of the brackets, said in `method` and `note`.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "estimate/threshold_trials.h"
#include "run_store.h"

namespace wetsweep {

// The F_f brackets of a study's done runs as threshold trials by point_json: arrested at the
// bracket's low step, fluid at its high step, the seed of the packing (a branch: its parent's
// seed). Runs in `withheld` and runs without an F_f bracket are left out.
std::map<std::string, std::vector<ThresholdTrial>> fluidization_trials(
    const std::vector<wetstore::RunRecord>& runs,
    const std::map<std::string, wetstore::RunResult>& results,
    const std::map<std::string, wetstore::Branch>& branches,
    const std::set<std::string>& withheld);

// One point's F_f estimate as JSON (F_f, F_f_low, F_f_high, statistical, method, note,
// interval, sigma, seeds = packings, trials = ramp brackets x 2).
nlohmann::json fluidization_point_json(const std::vector<ThresholdTrial>& trials);

// By point_json, for results, the report and the figures (under "fluidization_model").
std::map<std::string, nlohmann::json> fluidization_points(
    const wetstore::Store& store, std::int64_t study_id,
    const std::map<std::string, std::string>& withheld);

}  // namespace wetsweep
