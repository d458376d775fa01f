// The fraction of a force's trials still flowing against time (Kaplan-Meier): an arrest at t_a
// is an event, a trial that ended fluid is censored at its length. The 95 % band is Greenwood's
// variance on the log(-log S) scale (Kalbfleisch & Prentice), which keeps it inside [0, 1].
#pragma once

#include <vector>

#include "estimate/threshold_trials.h"

namespace wetsweep {

struct SurvivalPoint {
  double t = 0;  // tau; S holds from t on (until the next point)
  double S = 1, low = 1, high = 1;
  int at_risk = 0, arrested = 0, censored = 0;  // at this t
};

struct SurvivalCurve {
  double F = 0;
  int trials = 0;
  std::vector<SurvivalPoint> points;  // the first is t = 0, S = 1
};

// One curve per distinct force, over the trials (longest per seed and force).
std::vector<SurvivalCurve> survival_by_force(const std::vector<ThresholdTrial>& trials);

}  // namespace wetsweep
