#include "plans/adaptive_plan.h"

#include "plans/bisection_plan.h"
#include "plans/branch_plan.h"
#include "plans/design_plan.h"

namespace wetsweep {

std::unique_ptr<AdaptivePlan> make_adaptive_plan(const PlanContext& ctx) {
  if (ctx.study.design) return make_design_plan(ctx);
  if (ctx.study.bisection) return make_bisection_plan(ctx);
  if (ctx.study.branches) return make_branch_plan(ctx);
  return nullptr;
}

}  // namespace wetsweep
