// F_s by a sequential design (measurement "F_s_design", docs/estimating_Fs.md): each round
// spends the free cores on the trials that add most to what the threshold model knows of F_s
// per worker-tau, choosing between
//   - a new seed (a fresh protocol-I packing) with one trial at a chosen force, as in Neyer's
//     D-optimal sensitivity test (one trial per specimen), and
//   - another trial of an existing seed inside what its trials leave open of its theta_s,
// and stops once F_s's 95 % interval is within the target or the budget is spent.
// What a trial adds: under the fitted model (mu, sigma), seed s holds
// I_s = (sigma^2 - v_s) / sigma^4 of Fisher information about mu, v_s = Var(theta_s | its
// trials) (the information of a measurement of theta_s with error variance m_s, v_s being
// its posterior variance: 1/v_s = 1/sigma^2 + 1/m_s), so a trial's gain is the expected drop
// of v_s (an existing seed) or sigma^2 - E v (a new one), divided by its expected worker-tau.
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
  bool finished = false;  // target reached, or budget spent and nothing running
  std::string why;        // one line: what it chose and why, or why it stopped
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
