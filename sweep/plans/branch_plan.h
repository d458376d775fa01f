// F_f from many fluidization branches of each solidified state (issue 4, beyond the paper):
// every run of an "F_f_branches" study is a parent (a ramp down to solidification, maybe
// followed by a drag quench); once it is done and ended arrested, `count` branches start from
// its last snapshot ("../<parent>/run.h5", relative to the branch's folder), each kicked by
// preparation.velocity_noise drawn from its own seed (1, 2, ...), and ramp up until they
// fluidize. The store records each branch's parent and snapshot; the point's F_f is the mean
// over all branches of all seeds.
#pragma once

#include <memory>

#include "plans/adaptive_plan.h"

namespace wetsweep {

std::unique_ptr<AdaptivePlan> make_branch_plan(const PlanContext& ctx);

// A branch's spec from its parent's canonical spec (exposed for the study's validation).
nlohmann::json branch_spec(const nlohmann::json& parent_canonical, const std::string& parent_id,
                           const BranchSettings& b, int index);

}  // namespace wetsweep
