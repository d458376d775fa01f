// F_s's interval where every packing has one trial (the design's data): an equal-tailed
// interval of mu's posterior under the reference prior flat in mu and in log s (density 1 / s),
// with the threshold likelihood (threshold_likelihood.h; for one trial per packing its sigma is
// s). For exact thresholds this prior gives the Student-t interval exactly; for binary verdicts
// from an adaptive design the profile-likelihood interval under-covered (87-93 % at 25-60
// trials, studies/fs_estimate/NOTES.md) and this one covers as stated, as the coverage test
// shows. Computed on a grid in mu and log s: once over the forces tried, then again around the
// interval found.
#pragma once

#include <vector>

#include "estimate/threshold_likelihood.h"

namespace wetsweep {

// The posterior level that F_s's 95 % interval is read at, for one trial per packing: 96 %, the
// level at which the design's interval covers 95 % on the synthetic studies (the 95 % posterior
// interval covered 93.2 % of 1,000 studies at sigma = 3 %, w = sigma / 2, the 96 % one 94.6 %;
// studies/fs_estimate/NOTES.md). A calibrated cutoff, as docs/estimating_Fs.md says.
inline constexpr double kSingleTrialLevel = 0.96;
// How much wider than its 95 % interval that one is, as a likelihood cutoff: the square of the
// normal's quantiles, (z_0.98 / z_0.975)^2 = (2.053749 / 1.959964)^2, so that the design fixes
// N for the interval it will report.
inline constexpr double kSingleTrialCutoffScale = 1.097990;

struct PosteriorInterval {
  double low = 0, high = 0, median = 0;
};

// `lowest`, `highest`: the forces tried. The prior spans mu over them widened by a quarter of
// their span, and s from 1e-3 to 2 times their span.
PosteriorInterval reference_posterior_interval(const std::vector<SeedData>& seeds, double lowest,
                                               double highest, double level = 0.95);

}  // namespace wetsweep
