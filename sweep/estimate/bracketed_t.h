// A 95 % interval for the population's threshold from seeds known only to lie in brackets:
// Student's t over the n seeds' thresholds, widened to every placement of each threshold
// within its seed's bracket (the union of the t intervals over the box of brackets). It is the
// fallback where the threshold model cannot be fitted (every seed on one ramp step, complete
// separation): the brackets then say where each seed is, but not how far apart the seeds are,
// and the union is the spread they cannot exclude. Whatever the true thresholds inside the
// brackets, their t interval lies inside this one, so it covers at least as often as t does
// for normal thresholds; it is never narrower than the hull of the brackets.
#pragma once

#include <vector>

#include "estimate/threshold_trials.h"

namespace wetsweep {

struct BracketedT {
  bool defined = false;  // two or more two-sided brackets
  int seeds = 0;
  double low = 0, high = 0;
  // True where the ends were found over every corner of the box (up to kExactSeeds seeds);
  // beyond, each end is an outer bound (the mean's extreme plus the largest spread about the
  // hull's centre), wider than the union, never narrower.
  bool exact = false;
};

inline constexpr int kBracketedTExactSeeds = 16;

// Over the two-sided brackets only; the caller decides what one-sided ones mean.
BracketedT bracketed_t_interval(const std::vector<SeedBracket>& brackets);

}  // namespace wetsweep
