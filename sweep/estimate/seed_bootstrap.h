// Resampling a point's seeds for a bootstrap over packings (collapse --bootstrap): the
// trials of n seeds drawn n times with replacement, each draw a seed of its own (a seed drawn
// twice counts twice, as two packings with the same threshold would), the trials of each seed
// kept together since they share its packing.
#pragma once

#include <random>
#include <vector>

#include "estimate/threshold_trials.h"

namespace wetsweep {

// The drawn seeds are renumbered 0 .. n-1 in the order drawn.
std::vector<ThresholdTrial> resample_seeds(const std::vector<ThresholdTrial>& trials,
                                           std::mt19937_64& rng);

}  // namespace wetsweep
