// Gear's fifth-order predictor-corrector for second-order equations (the paper's integrator;
// Allen & Tildesley, Poeschel & Schwager), on the scaled derivatives
// r_k = dt^k / k! d^k r / dt^k, k = 0..5. Predictor: Pascal's triangle. Corrector, with
// Delta = dt^2/2 a(r_pred) - r2_pred: r_k += c_k Delta, c = (3/20, 251/360, 1, 11/18, 1/6,
// 1/60); c_0 = 3/16 while the velocity-dependent drag is on (Gear's coefficient for forces
// that depend on velocity).
#pragma once

#include <vector>

#include "integrate/integrator.h"

namespace wetsim {

class GearPredictorCorrector final : public Integrator {
 public:
  explicit GearPredictorCorrector(double dt) : Integrator(dt) {}
  const char* name() const override { return "gear5"; }
  void start(State& s, ForceField& ff, const Environment& env) override;
  PairForceSums step(State& s, ForceField& ff, const Environment& env) override;

 private:
  std::vector<double> dy_pred_;  // scratch within one step (for the field's work)
  std::vector<double> g_;        // scratch: the field at the predicted positions
};

}  // namespace wetsim
