#include "engine/forcing_plan.h"

#include <cmath>

namespace wetsim {

std::uint64_t steps_for(double duration, double dt) {
  const long long n = std::llround(duration / dt);
  return n < 1 ? 1 : static_cast<std::uint64_t>(n);
}

const char* step_kind_name(StepKind k) {
  switch (k) {
    case StepKind::kFixed:
      return "fixed";
    case StepKind::kInitialHold:
      return "initial_hold";
    case StepKind::kRampStep:
      return "ramp_step";
    case StepKind::kQuench:
      return "quench";
  }
  return "?";
}

std::vector<ForcingStep> make_forcing_plan(const ForcingParams& forcing, double dt) {
  std::vector<ForcingStep> plan;
  for (std::size_t s = 0; s < forcing.stages.size(); ++s) {
    const ForcingStage& st = forcing.stages[s];
    ForcingStep base;
    base.stage = static_cast<std::int32_t>(s);
    if (st.schedule == "fixed") {
      base.kind = StepKind::kFixed;
      base.F_e = st.F_e;
      base.steps = steps_for(st.duration, dt);
      base.early_stop = st.early_stop;
      base.arrested_steps = steps_for(st.arrested_time, dt);
      plan.push_back(base);
    } else if (st.schedule == "quench") {
      base.kind = StepKind::kQuench;
      base.F_e = st.F_e;
      base.drag = st.drag;
      base.steps = steps_for(st.duration, dt);
      plan.push_back(base);
    } else {  // ramp
      const int dir = st.stop < st.start ? -1 : 1;
      base.ramp_direction = dir;
      base.stop_at_transition = st.stop_at_transition;
      if (st.initial_hold > 0) {
        ForcingStep hold = base;
        hold.kind = StepKind::kInitialHold;
        hold.F_e = st.start;
        hold.steps = steps_for(st.initial_hold, dt);
        plan.push_back(hold);
      }
      // Values from the integer k, not by repeated addition, so 0.02 - 32 * 0.0005 is 0.004
      // to rounding; the small tolerance keeps `stop` itself in the ramp.
      const auto K =
          static_cast<std::int64_t>(std::floor(std::fabs(st.stop - st.start) / st.step + 1e-9));
      for (std::int64_t k = 1; k <= K; ++k) {
        ForcingStep r = base;
        r.kind = StepKind::kRampStep;
        r.F_e = st.start + dir * static_cast<double>(k) * st.step;
        r.steps = steps_for(st.hold, dt);
        plan.push_back(r);
      }
    }
  }
  return plan;
}

}  // namespace wetsim
