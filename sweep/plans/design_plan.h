// The plan of an "F_s_design" study: per state point, next_design_trials (design_step.h) on
// the point's trials in the store. Each seed used is a chain of the store (key "design/<the
// seed's template run id>"), so the per-seed brackets and trials show as a bisection's do;
// a finished point's chains are closed with the design's reason as their note.
#pragma once

#include <memory>

#include "plans/adaptive_plan.h"

namespace wetsweep {

std::unique_ptr<AdaptivePlan> make_design_plan(const PlanContext& ctx);

}  // namespace wetsweep
