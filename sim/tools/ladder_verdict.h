// What the accuracy ladder (accuracy_ladder.h) concludes, as code, so that the default time
// step can be checked against the ladder's own numbers (tests/test_ladder_verdict.cpp reads the
// committed docs/accuracy_ladder.csv). Per integrator and exponent, over the capillary rungs:
//   dt_dvy:     the largest dt such that it and every smaller stable rung give <Delta v_y>
//               within the tolerance (1 %) of the smallest rung, or within two combined
//               standard errors where the noise is larger than that;
//   dt_balance: the largest dt such that it and every smaller rung close the energy balance
//               (injected = dissipated + change of mechanical energy) within the tolerance;
//   dt:         the smaller of the two: what a default time step may be.
#pragma once

#include <string>
#include <vector>

namespace wetsim {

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

}  // namespace wetsim
