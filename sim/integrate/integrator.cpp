#include "integrate/integrator.h"

#include <stdexcept>

#include "integrate/gear_predictor_corrector.h"
#include "integrate/velocity_verlet.h"

namespace wetsim {

std::unique_ptr<Integrator> make_integrator(const std::string& name, double dt,
                                            const std::string& bridge_events) {
  if (bridge_events != "exact" && bridge_events != "step") {
    throw std::invalid_argument("unknown bridge event timing '" + bridge_events +
                                "' (allowed: exact, step)");
  }
  if (name == "verlet") return std::make_unique<VelocityVerlet>(dt, bridge_events == "exact");
  if (name == "gear5") {
    if (bridge_events == "exact") {
      throw std::invalid_argument("exact bridge events are built for verlet, not gear5");
    }
    return std::make_unique<GearPredictorCorrector>(dt);
  }
  throw std::invalid_argument("unknown integrator '" + name + "' (allowed: verlet, gear5)");
}

}  // namespace wetsim
