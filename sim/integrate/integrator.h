// One interface for the time integrators, chosen per run (numerics.integrator). Each advances
// the State by one dt under the Environment of that step, evaluates the forces exactly once
// (so bridge transitions are committed once per step), and adds the field's work and the
// drag's work to the State's accumulators. Everything an integrator carries from step to
// step lives in the State (Gear's scaled derivatives included), so checkpoints are exact.
#pragma once

#include <memory>
#include <string>

#include "forces/force_field.h"
#include "state/state.h"

namespace wetsim {

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual const char* name() const = 0;
  // Sets up what the integrator needs at the current instant (forces; Gear's derivatives)
  // from positions and velocities. Called once when a run starts, never on resume.
  virtual void start(State& s, ForceField& ff, const Environment& env) = 0;
  virtual PairForceSums step(State& s, ForceField& ff, const Environment& env) = 0;
  double dt() const { return dt_; }

 protected:
  explicit Integrator(double dt) : dt_(dt) {}
  double dt_;
};

// bridge_events: "exact" or "step" (NumericsParams::bridge_events, resolved); exact is verlet's.
std::unique_ptr<Integrator> make_integrator(const std::string& name, double dt,
                                            const std::string& bridge_events);

}  // namespace wetsim
