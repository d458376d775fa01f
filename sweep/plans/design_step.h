// F_s by a sequential design (measurement "F_s_design", docs/estimating_Fs.md), one trial per
// fresh protocol-I packing, as in sensitivity testing where a specimen is tested once. A fresh
// packing at force F arrests within T with probability Phi((mu - F) / s), s^2 = sigma^2 + w^2
// (the spread over packings plus the within-packing noise), so the design estimates the
// estimand F_s(T) = mu and s directly and never needs to separate sigma from w. Two parts:
//   I   both verdicts, as in Neyer's D-optimal test (B. T. Neyer, Technometrics 36, 61-70,
//       1994): the first round spreads the free cores over [low, high]; while every verdict is
//       the same, step outward by 1.5 sigma_g (sigma_g the guess of s);
//   II  Dror and Steinberg's sequential Bayesian D-optimal design (JASA 103, 288-298, 2008):
//       the force that most raises the posterior mean of log det of the probit's Fisher
//       information (plans/d_optimal.h), under a flat prior in mu and log s.
// Departures, and why:
//   - Part II replaces Neyer's parts II and III (a gap bisection, then the plug-in D-optimal
//     force at the maximum-likelihood (mu, s)). Measured on the synthetic studies, the plug-in
//     put every trial at one force whenever its early s was small by chance, and the data then
//     never corrected it (coverage 73-76 % at the stop); the posterior keeps the trials spread.
//   - The gain is per expected worker-tau (an arrested trial stops early, a fluid one runs all
//     of T; each packing's preparation is added to both).
//   - A round plans as many trials as there are free cores, greedily, each pick counting the
//     ones before it (information does not depend on the verdicts), and only once the round
//     before is done: the trials never depend on which one finished first.
//   - Forces are rounded to a grid so run ids follow from the results.
//   - Neither paper has a stopping rule for an interval: N is fixed once, fix_after trials after
//     the first overlap of arrested and fluid verdicts, from the posterior then (its mean mu and
//     median s): the N at which F_s's 95 % half-interval is expected to be target x F_s.
//     Fixing N from early data, not stopping at the first narrow interval, keeps the interval
//     at the stop honest (a stop at the first crossing covered 86-89 %; a second stage fixed
//     again where the first N left the interval wider than the target, as in Stein's two-stage
//     test, covered 88.7 % at sigma = 6 %, studies/fs_estimate/NOTES.md).
// A pure function of the trials, read only between rounds: the same trials are planned
// whatever the order in which they finish, so a study resumed, moved or rerun with other
// timings plans the same trials.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "estimate/threshold_fit.h"

namespace wetsweep {

struct DesignSettings {
  double low = 0, high = 0;   // where F_s is expected: the first round's forces span it
  double sigma_guess = 0;     // Neyer's sigma_g, a guess of s; 0: (high - low) / 6
  double target = 0.02;       // N aims at a 95 % half-interval of target F_s
  double budget_tau = 0;      // worker-tau for the point (0: no limit)
  int min_seeds = 3;          // packings (one trial each) before it may stop
  int max_seeds = 32;         // the pool: seeds first_seed ... first_seed + max_seeds - 1
  int fix_after = 10;         // settled trials after the first overlap before N is fixed
  std::int64_t first_seed = 1;
  double duration = 0;          // tau of every trial (a fluid one runs it all)
  double arrested_time = 200;   // a trial stops once arrested this long
  double preparation_tau = 0;   // worker-tau to prepare a packing, charged once per seed
};

struct PlannedTrial {
  std::int64_t seed = 0;
  double F = 0;
  friend bool operator==(const PlannedTrial&, const PlannedTrial&) = default;
};

struct DesignStep {
  std::vector<PlannedTrial> next;
  // N trials done, budget spent or the seed pool used up, and nothing running.
  bool finished = false;
  std::string why;  // one line: what it chose and why, or why it stopped
  int part = 1;     // the part (1: one verdict only so far, 2: Bayesian D-optimal)
  int fixed_trials = 0;  // N, once fixed (0 before)
  ThresholdEstimate estimate;
  double spent_tau = 0;  // worker-tau of the trials done, their preparations included
};

// `done`: every trial of the point with its outcome; `running`: planned, not yet done.
DesignStep next_design_trials(const std::vector<ThresholdTrial>& done,
                              const std::vector<PlannedTrial>& running, const DesignSettings& s,
                              int free_slots);

// The force grid of a design: target (or 1 % for none) x the middle of [low, high] / 20. Forces
// are rounded to it, so run ids follow from the results alone.
double design_grid(const DesignSettings& s);

// Worker-tau a done trial took: to its arrest plus the arrested window, or its whole length.
double trial_cost(const ThresholdTrial& t, double arrested_time);

}  // namespace wetsweep
