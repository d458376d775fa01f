// The protocol-I trials of a study's chains as the threshold model reads them (seed, force,
// length, outcome, arrest time), gathered from the store: the design plan decides from them and
// the reports estimate F_s from them, whatever chain, round or extension they came from.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "estimate/threshold_trials.h"
#include "plans/design_step.h"
#include "run_store.h"

namespace wetsweep {

struct PointTrials {
  std::vector<ThresholdTrial> done;
  std::vector<PlannedTrial> running;  // registered, not done yet
  std::vector<std::string> failed;    // "run id at F_e = x: why"
  std::vector<std::string> undetermined;
  double worker_seconds = 0;  // wall time of the done trials, summed
};

// By the chains' point_json. Runs in `withheld` are left out (their files fail verification).
std::map<std::string, PointTrials> trials_by_point(const wetstore::Store& store,
                                                   std::int64_t study_id,
                                                   const std::set<std::string>& withheld = {});

}  // namespace wetsweep
