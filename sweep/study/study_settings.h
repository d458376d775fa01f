// The settings sections of a study ("bisection", "design", "branches") as types, with the
// default trial duration they derive: what the reader fills (study.h, study_fields.h) and the
// plans read, apart from the study itself so that the section descriptions need not include it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>

namespace wetsweep {

// The default trial duration at box size L: max(1000, kTrialTauPerL L) tau. Arrest times of
// protocol-I packings grow with L, roughly as 4 L (median 80, 149, 338, 439 tau at L = 18,
// 40, 80, 120 under 0.8, 0.8, 0.91, 0.94 F_s); the slowest arrests of the bisection trials,
// nearer F_s, took up to 723 tau at L <= 40 (studies/large_L/NOTES.md, "How long arrest takes").
inline constexpr double kTrialTauPerL = 25.0;
inline double default_trial_duration(double L) { return std::max(1000.0, kTrialTauPerL * L); }

// "F_s_bisection": F_s per state point and seed from protocol-I fixed-force runs, the
// bracket [low, high] narrowed until high - low <= tolerance (bisection_plan.h).
struct BisectionSettings {
  double low = 0, high = 0, tolerance = 0;
  // Tau of each trial; a fluid trial runs it all. 0 (the default): default_trial_duration(L),
  // from the arrest times measured against L (studies/large_L/NOTES.md, "How long arrest takes").
  double duration = 0;
  double arrested_time = 200;  // a trial stops early once arrested this long
  int trials_per_round = 0;    // 0: from the workers at launch (1 to 4 per chain)
  int max_rounds = 12;         // rounds before a chain that finds no bracket fails
  // Below F_s fluid is transient (arrest is absorbing): a fluid trial below an arrested one
  // only says "not arrested yet". It is extended (its duration doubled, going on from its
  // own state) up to this many times before the point is called non-monotone.
  int max_extensions = 2;
  // Extensions of the bracket's fluid end before a chain closes, where `duration` is short
  // against the arrest times at this L (0: none).
  int confirm_extensions = 0;
};

// "F_s_design": F_s per state point by the sequential design of plans/design_step.h, one trial
// per packing. It takes the "bisection" object for the trials (low and high: where F_s is
// expected; duration, arrested_time; tolerance is not used) and a "design" object for the
// stopping rule; the seed axis (preparation.seed, a range) is the pool of packings it may use.
struct DesignOptions {
  double target = 0.02;   // N aims at F_s's 95 % half-interval = target F_s
  double budget_tau = 0;  // worker-tau per state point (0: no limit)
  int min_seeds = 3;
};

// "F_f_branches": each run (a ramp down to solidification, maybe a quench) is the parent of
// `count` ramp-up branches from its last snapshot, kicked by velocity_noise (branch_plan.h).
struct BranchSettings {
  int count = 8;
  double velocity_noise = 1e-4;
  std::int64_t snapshot_frame = -1;
  nlohmann::json forcing;  // the branches' "forcing" object (must hold a ramp up)
};

}  // namespace wetsweep
