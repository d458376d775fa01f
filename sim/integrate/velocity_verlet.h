// Velocity Verlet (kick-drift-kick), symplectic and second order without drag. With the
// drag of Eq. (5) on, the closing half kick treats -b v implicitly, which keeps it stable for
// any b dt / m and exact for a constant force.
#pragma once

#include <vector>

#include "integrate/exact_bridge_events.h"
#include "integrate/integrator.h"

namespace wetsim {

class VelocityVerlet final : public Integrator {
 public:
  // exact_events: place bridge events inside the step (exact_bridge_events.h).
  VelocityVerlet(double dt, bool exact_events) : Integrator(dt), exact_events_(exact_events) {}
  const char* name() const override { return "verlet"; }
  void start(State& s, ForceField& ff, const Environment& env) override;
  PairForceSums step(State& s, ForceField& ff, const Environment& env) override;

 private:
  // Scratch within one step: the field at the new positions, per-disk work terms.
  std::vector<double> g_, w_, dw_;
  bool exact_events_;
  BridgeEvents events_;
  ExactBridgeEvents placement_;
};

}  // namespace wetsim
