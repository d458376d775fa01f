// F_s and F_f from the steps of a ramp (docs/architecture.md, "Protocols and forcing"): in a ramp
// down F_s is the midpoint of the last fluid step and the first arrested one (low/high bracket it);
// in a ramp up F_f is the midpoint of the last arrested step and the first fluid one.
#pragma once

#include <optional>
#include <vector>

#include "engine/forcing_plan.h"
#include "state/state.h"

namespace wetsim {

struct CriticalForce {
  double estimate = 0, low = 0, high = 0;
};

struct CriticalForces {
  std::optional<CriticalForce> F_s, F_f;
};

CriticalForces critical_forces(const std::vector<StepSummary>& steps,
                               const std::vector<ForcingStep>& plan);

}  // namespace wetsim
