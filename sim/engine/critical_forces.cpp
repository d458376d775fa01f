#include "engine/critical_forces.h"

namespace wetsim {
namespace {

int direction_of_stage(const std::vector<ForcingStep>& plan, std::int32_t stage) {
  for (const ForcingStep& p : plan) {
    if (p.stage == stage) return p.ramp_direction;
  }
  return 0;
}

}  // namespace

CriticalForces critical_forces(const std::vector<StepSummary>& steps,
                               const std::vector<ForcingStep>& plan) {
  CriticalForces out;
  for (std::size_t k = 1; k < steps.size(); ++k) {
    const StepSummary& a = steps[k - 1];
    const StepSummary& b = steps[k];
    if (a.stage != b.stage) continue;
    const int dir = direction_of_stage(plan, b.stage);
    if (dir < 0 && !out.F_s && a.arrested == 0 && b.arrested == 1) {
      out.F_s = CriticalForce{0.5 * (a.F_e + b.F_e), b.F_e, a.F_e};
    }
    if (dir > 0 && !out.F_f && a.arrested == 1 && b.arrested == 0) {
      out.F_f = CriticalForce{0.5 * (a.F_e + b.F_e), a.F_e, b.F_e};
    }
  }
  return out;
}

}  // namespace wetsim
