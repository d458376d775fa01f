// The forcing schedule flattened into steps of constant environment (docs/architecture.md,
// "Protocols and forcing"): a fixed-force stage is one step; a ramp is its initial hold at `start`
// followed by steps start -/+ k*step, k = 1..K, each held `hold`; a quench is one step with drag
// on. The plan is derived from the spec, so a checkpoint stores only the index into it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spec/run_spec.h"

namespace wetsim {

enum class StepKind : std::int32_t { kFixed = 0, kInitialHold = 1, kRampStep = 2, kQuench = 3 };

struct ForcingStep {
  std::int32_t stage = 0;
  StepKind kind = StepKind::kFixed;
  double F_e = 0;
  double drag = 0;
  std::uint64_t steps = 0;  // duration in time steps
  bool early_stop = false;  // fixed stages: stop once arrested for arrested_steps
  std::uint64_t arrested_steps = 0;
  bool stop_at_transition = false;
  int ramp_direction = 0;  // -1 down, +1 up, 0 not a ramp
};

std::vector<ForcingStep> make_forcing_plan(const ForcingParams& forcing, double dt);

std::uint64_t steps_for(double duration, double dt);  // rounded, at least 1
const char* step_kind_name(StepKind k);

}  // namespace wetsim
