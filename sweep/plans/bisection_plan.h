// F_s by bisection over protocol-I fixed-force runs (the paper's Fig. 3): for each state
// point and seed (a chain), trial forces are run until the bracket [low, high] (arrested at
// low, fluid at high) is narrower than the tolerance. Each round runs the k forces that cut
// the bracket into k + 1 equal parts at once (k = trials_per_round, by default the workers
// per chain at launch, 1 to 4); round 0 also runs both ends, so the bracket is verified, and
// an end that fails (fluid at low, arrested at high) is widened by halving or doubling.
// Trial forces are rounded to a grid of tolerance / 16, so a chain's decisions, and hence
// its run ids, are a function of the results alone: a resumed study plans the same trials.
#pragma once

#include <map>
#include <memory>
#include <vector>

#include "plans/adaptive_plan.h"

namespace wetsweep {

std::unique_ptr<AdaptivePlan> make_bisection_plan(const PlanContext& ctx);

// The next trial forces of a chain, given what its trials found so far; empty with *closed
// set when the bracket is within tolerance (then low and high hold it). The bracket trusts
// arrest: [highest arrested, lowest fluid above it]. Exposed for tests.
struct BisectionStep {
  std::vector<double> next;
  bool closed = false;
  double low = 0, high = 0;
  // Fluid trials below the highest arrested one (not used: arrest is absorbing, see the
  // plan's extensions), and the bracket that trusting them would give.
  int non_monotone = 0;
  double fluid_low = 0, fluid_high = 0;
};
BisectionStep next_trials(const std::vector<double>& arrested, const std::vector<double>& fluid,
                          double tolerance, int k);

// Round 0 of a chain: both ends of [low, high] and the k forces cutting it into k + 1 equal
// parts, on the grid. Exposed for tests.
std::vector<double> first_trials(double low, double high, double tolerance, int k);

// Fluid forces (with the extensions their trials had) below the highest arrested force whose
// trials may be extended once more: below F_s fluid is transient and arrest absorbing, so such
// a trial only says "not arrested yet". Exposed for tests.
std::vector<double> fluid_to_extend(const std::vector<double>& arrested,
                                    const std::map<double, int>& fluid_extensions,
                                    int max_extensions);

}  // namespace wetsweep
