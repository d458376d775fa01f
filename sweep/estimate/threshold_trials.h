// The data of a threshold estimate: protocol-I fixed-force trials of one state point, each
// seed s a packing with its own threshold theta_s (it arrests under F < theta_s, flows above).
// A trial that arrested at t_a also says "arrested by t" for every t >= t_a it ran; a fluid
// trial says "not arrested by its length" and nothing about longer horizons
// (docs/estimating_Fs.md).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace wetsweep {

struct ThresholdTrial {
  std::int64_t seed = 0;
  double F = 0;             // the fixed force F_e
  double length = 0;        // tau it was run for (its duration, extensions included)
  bool arrested = false;    // arrested within `length`
  double arrest_time = -1;  // tau from the start of forcing to the quiet window (arrested only)
  // Distinct trajectories of one packing (F_f branches, each kicked by its own velocity
  // noise) are distinct trials even at one force; 0 for a packing's one deterministic
  // trajectory, where a repeat at one force is an extension of the same trial.
  int trajectory = 0;
};

// A trial's outcome at horizon T (tau): arrested by T, fluid at T, or no answer (it ended
// fluid before T, so it cannot say).
enum class Outcome { kArrested, kFluid, kCensored };
inline Outcome outcome_at(const ThresholdTrial& t, double horizon) {
  if (t.arrested && t.arrest_time <= horizon) return Outcome::kArrested;
  if (t.length >= horizon) return Outcome::kFluid;
  return Outcome::kCensored;
}

// What one seed's trials say about its theta_s at a horizon, trusting each verdict: the
// highest arrested force below which it arrests (low, -inf if none) and the lowest fluid force
// above it (high, +inf if none). non_monotone counts fluid trials at or below `low`.
struct SeedBracket {
  std::int64_t seed = 0;
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  int trials = 0;  // informative at this horizon
  int non_monotone = 0;
  bool two_sided() const {
    return low > -std::numeric_limits<double>::infinity() &&
           high < std::numeric_limits<double>::infinity();
  }
};

// Per seed (ordered by seed), from the trials answering at `horizon`. Per seed, force and
// trajectory only the longest trial counts (an extension repeats its source's verdicts up to
// the source's length).
std::vector<SeedBracket> seed_brackets(const std::vector<ThresholdTrial>& trials, double horizon);

// The trials with, per (seed, force, trajectory), only the longest one kept.
std::vector<ThresholdTrial> longest_per_force(const std::vector<ThresholdTrial>& trials);

}  // namespace wetsweep
