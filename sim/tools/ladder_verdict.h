// What the accuracy ladder (accuracy_ladder.h) concludes, as code, so that the default time
// step can be checked against the ladder's own numbers (tests/test_ladder_verdict.cpp reads the
// committed tests/data/accuracy_ladder.csv). Per integrator and exponent, over the capillary rungs:
//   dt_dvy:     the largest dt such that it and every smaller stable rung give <Delta v_y>
//               within the tolerance (1 %) of the smallest rung, or within two combined
//               standard errors where the noise is larger than that;
//   dt_balance: the largest dt such that it and every smaller rung close the energy balance
//               (injected = dissipated + change of mechanical energy) within the tolerance;
//   dt:         the smaller of the two: what a default time step may be.
#pragma once

#include <string>
#include <vector>

#include "spec/run_spec.h"

namespace wetsim {

// The ladder's integrator labels: "verlet" and "gear5" with their own bridge event timing
// (exact and step), and "verlet-step", verlet with the events booked at the step's end (what
// verlet did before exact events), so that the ladder shows the two timings side by side.
inline void set_ladder_integrator(NumericsParams& n, const std::string& label) {
  const bool step = label == "verlet-step";
  n.integrator = step ? "verlet" : label;
  n.bridge_events = step ? "step" : "";
}

struct LadderRung {
  std::string integrator;
  double exponent = 0, dt = 0;
  bool stable = true;
  double dvy = 0, dvy_se = 0, balance_residual = 0;
};

struct LadderVerdict {
  std::string integrator;
  double exponent = 0;
  double reference_dt = 0;                    // the smallest stable rung
  double dt_dvy = 0, dt_balance = 0, dt = 0;  // 0: no rung qualifies
};

std::vector<LadderVerdict> ladder_verdicts(const std::vector<LadderRung>& rungs,
                                           double tolerance = 0.01);

// The capillary rows of a `wetsim bench accuracy --csv` file. Throws std::runtime_error naming
// the file and the line if it cannot be read.
std::vector<LadderRung> read_ladder_csv(const std::string& path);

// The F_s ladder (issue 13, studies/time_step/fs_dt_ladder.json, tests/data/fs_dt_ladder.csv): F_s by bisection
// over the seeds, per box size and dt. A rung agrees with the smallest dt of its L when the two
// F_s differ by at most two combined errors, each the standard error over the seeds but at
// least the bisection's resolution, tolerance / 2: a seed's F_s is the midpoint of a final
// bracket up to `tolerance` wide, and where the seeds all land in one bracket their spread says
// nothing finer. So one bracket apart agrees (1 < 2 sqrt(2) / 2), two do not.
// dt_Fs is the largest dt such that it and every smaller rung agree at every L. The ladder's
// trials also hold the energy balance in the states F_s is about, arrested ones included (the
// accuracy ladder's scene is fluidized): dt_balance is the largest dt such that it and every
// smaller rung had no failed trial and every trial's worst balance residual, over the guard's
// throughput (injected + drag + |bridge loss| + N eps), within the tolerance (1 %).
struct FsRung {
  double L = 0, dt = 0;
  int n = 0;  // seeds with an F_s
  double Fs = 0, Fs_se = 0, tolerance = 0;
  int failed = 0;            // trials that stopped on a guard
  double worst_balance = 0;  // the largest residual / throughput over the rung's trials
};

struct FsVerdict {
  double dt_Fs = 0, dt_balance = 0, dt = 0;  // 0: not even the second-smallest rung qualifies
  std::vector<double> sizes;
};

double fs_rung_error(const FsRung& r);
FsVerdict fs_ladder_verdict(const std::vector<FsRung>& rungs, double balance_tolerance = 0.01);

// The rows of tests/data/fs_dt_ladder.csv (columns L, dt, n, Fs, Fs_se, tolerance, failed,
// worst_balance). Throws
// std::runtime_error naming the file and the line if it cannot be read.
std::vector<FsRung> read_fs_ladder_csv(const std::string& path);

}  // namespace wetsim
