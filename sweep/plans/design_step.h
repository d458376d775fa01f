// F_s by a sequential design (measurement "F_s_design", docs/estimating_Fs.md): each round
// spends the free cores on the trials that add most to what the threshold model knows of F_s
// per worker-tau, choosing between
//   - a new seed (a fresh protocol-I packing) with one trial at a chosen force, as in Neyer's
//     D-optimal sensitivity test (one trial per specimen), and
//   - another trial of an existing seed inside what its trials leave open of its theta_s,
// and stops once F_s's 95 % interval is within the target or the budget is spent.
// What a trial adds: under the fitted model (mu, sigma) seed s is known to a fraction
// f_s = 1 - Var(theta_s | its trials) / sigma^2 of an exact observation, and F_s's half-interval
// is taken as the Student-t one of sum f exact thresholds with sum f^2 - 1 degrees of freedom
// (a half-known seed says less of the spread than of the mean). A trial's gain is the expected
// drop of that width over its two outcomes, divided by its expected worker-tau.
// It stops once the interval is within the target from at least min_seeds seeds bracketed on
// both sides, or once the budget is spent.
// A pure function of the trials: the same store plans the same next trials.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "estimate/threshold_fit.h"

namespace wetsweep {

struct DesignSettings {
  double low = 0, high = 0;  // where F_s is expected: the first round's forces span it
  double target = 0.02;      // stop when (high - low) / 2 <= target F_s (95 % interval)
  double budget_tau = 0;     // worker-tau for the point (0: no limit)
  int min_seeds = 3, max_seeds = 32;
  std::int64_t first_seed = 1;  // seeds first_seed, first_seed + 1, ...
  double duration = 0;          // tau of every trial (a fluid one runs it all)
  double arrested_time = 200;   // a trial stops once arrested this long
};

struct PlannedTrial {
  std::int64_t seed = 0;
  double F = 0;
  friend bool operator==(const PlannedTrial&, const PlannedTrial&) = default;
};

struct DesignStep {
  std::vector<PlannedTrial> next;
  // Target reached, budget spent or no trial left that adds information, and nothing running.
  bool finished = false;
  std::string why;  // one line: what it chose and why, or why it stopped
  ThresholdEstimate estimate;
  double spent_tau = 0;  // worker-tau of the trials done
};

// `done`: every trial of the point with its outcome; `running`: planned, not yet done.
DesignStep next_design_trials(const std::vector<ThresholdTrial>& done,
                              const std::vector<PlannedTrial>& running, const DesignSettings& s,
                              int free_slots);

// The force grid of a design (target, or 1 % for none, x the middle of [low, high] / 4): forces are
// rounded to it, so run ids follow from the results alone.
double design_grid(const DesignSettings& s);

// Worker-tau a done trial took: to its arrest plus the arrested window, or its whole length.
double trial_cost(const ThresholdTrial& t, double arrested_time);

}  // namespace wetsweep
