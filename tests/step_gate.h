// For the synthetic harnesses that add bisection seeds one at a time until F_s's interval is
// within a target: whether the step model's interval (FitOptions::within_seed_noise off, some
// ten times cheaper than the fit with w profiled) is within 1.5 x the target. Only then is the
// full fit asked whether the chains may stop, so most of the fits are cheap. Measured against
// asking the full fit after every seed (sigma = 3 % of F_s, studies/fs_estimate/NOTES.md): with
// 1.5 no stop moved (0 of 60 studies at w = sigma / 2, 0 of 30 at w = 2 sigma); with 1.2, 8 of 30
// moved at w = 2 sigma, where profiling w narrows some intervals by more than a fifth.
#pragma once

#include <vector>

#include "estimate/threshold_fit.h"

namespace wetsweep {

inline bool step_model_near_target(const std::vector<ThresholdTrial>& chains, double horizon,
                                   double target) {
  FitOptions step_only;
  step_only.sigma_interval = false;
  step_only.within_seed_noise = false;
  const ThresholdEstimate e = estimate_threshold(chains, horizon, step_only);
  return e.statistical && 0.5 * (e.Fs_high - e.Fs_low) <= 1.5 * target * e.Fs;
}

}  // namespace wetsweep
