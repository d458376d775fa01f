#include "integrate/integrator.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

#include "integrate/gear_predictor_corrector.h"
#include "integrate/velocity_verlet.h"
#include "spec/variants.h"

namespace wetsim {

std::unique_ptr<Integrator> make_integrator(const std::string& name, double dt,
                                            const std::string& bridge_events) {
  if (bridge_events != "exact" && bridge_events != "step") {
    throw std::invalid_argument("unknown bridge event timing '" + bridge_events +
                                "' (allowed: exact, step)");
  }
  const IntegratorVariant* v = find_integrator(name);
  if (!v) {
    throw std::invalid_argument(fmt::format("unknown integrator '{}' (allowed: {})", name,
                                            fmt::join(kIntegratorNames, ", ")));
  }
  const bool exact = bridge_events == "exact";
  if (exact && !v->exact_bridge_events) {
    throw std::invalid_argument(
        fmt::format("exact bridge events are built for verlet, not {}", v->name));
  }
  switch (v->kind) {
    case IntegratorKind::kVerlet:
      return std::make_unique<VelocityVerlet>(dt, exact);
    case IntegratorKind::kGear5:
      return std::make_unique<GearPredictorCorrector>(dt);
  }
  throw std::logic_error("make_integrator: a variant without a case");
}

}  // namespace wetsim
