// Small run specs shared by the engine-level tests: a few hundred disks, short phases, so
// that a whole run with preparation and a ramp takes well under a second.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "spec/run_spec.h"
#include "temp_dir.h"

namespace wetsim::testing {

// phi = 0.7, eps = 0.01, L = 12 (124 disks), quick preparation, a short ramp down then up
// (so the run crosses stage boundaries with bridges alive).
inline RunSpec small_ramp_spec(const std::string& integrator) {
  RunSpec s;
  s.model.L = 12;
  s.numerics.integrator = integrator;
  s.preparation.inflation_time = 5;
  s.preparation.relax_max_overlap = 1e-2;
  s.preparation.relax_max_kinetic = 1e-4;
  ForcingStage down;
  down.schedule = "ramp";
  down.start = 0.04;
  down.stop = 0.02;
  down.step = 0.01;
  down.hold = 4;
  down.initial_hold = 4;
  ForcingStage up = down;
  up.start = 0.02;
  up.stop = 0.03;
  up.initial_hold = 0;
  s.forcing.stages = {down, up};
  s.output.series_every = 0.5;
  s.output.sample_every = 0.05;
  s.output.snapshot_every = 3;
  return s;
}

// One fixed-force stage; with an early stop once arrested for `arrested_time` tau.
inline ForcingStage fixed_stage(double F_e, double duration,
                                std::optional<double> arrested_time = {}) {
  ForcingStage st;
  st.schedule = "fixed";
  st.F_e = F_e;
  st.duration = duration;
  if (arrested_time) {
    st.early_stop = true;
    st.arrested_time = *arrested_time;
  }
  return st;
}

inline std::string fresh_dir(const std::string& name) {
  return fresh_test_dir("wetsim_test", name);
}

}  // namespace wetsim::testing
