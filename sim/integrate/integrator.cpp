#include "integrate/integrator.h"

#include <stdexcept>

#include "integrate/gear_predictor_corrector.h"
#include "integrate/velocity_verlet.h"

namespace wetsim {

std::unique_ptr<Integrator> make_integrator(const std::string& name, double dt) {
  if (name == "verlet") return std::make_unique<VelocityVerlet>(dt);
  if (name == "gear5") return std::make_unique<GearPredictorCorrector>(dt);
  throw std::invalid_argument("unknown integrator '" + name + "' (allowed: verlet, gear5)");
}

}  // namespace wetsim
