#include "estimate/threshold_trials.h"

#include <algorithm>
#include <map>
#include <tuple>

namespace wetsweep {

std::vector<ThresholdTrial> longest_per_force(const std::vector<ThresholdTrial>& trials) {
  std::map<std::tuple<std::int64_t, double, int>, ThresholdTrial> longest;
  for (const ThresholdTrial& t : trials) {
    auto [it, fresh] = longest.try_emplace({t.seed, t.F, t.trajectory}, t);
    if (!fresh && t.length > it->second.length) it->second = t;
  }
  std::vector<ThresholdTrial> out;
  for (const auto& [key, t] : longest) out.push_back(t);
  return out;
}

std::vector<SeedBracket> seed_brackets(const std::vector<ThresholdTrial>& trials, double horizon) {
  std::map<std::int64_t, SeedBracket> by_seed;
  std::map<std::int64_t, std::vector<double>> fluid_of;
  for (const ThresholdTrial& t : longest_per_force(trials)) {
    const Outcome o = outcome_at(t, horizon);
    if (o == Outcome::kCensored) continue;
    SeedBracket& b = by_seed[t.seed];
    b.seed = t.seed;
    ++b.trials;
    if (o == Outcome::kArrested) {
      b.low = std::max(b.low, t.F);
    } else {
      fluid_of[t.seed].push_back(t.F);
    }
  }
  std::vector<SeedBracket> out;
  for (auto& [seed, b] : by_seed) {
    for (double f : fluid_of[seed]) {
      if (f > b.low) {
        b.high = std::min(b.high, f);
      } else {
        ++b.non_monotone;  // arrest is trusted: it is absorbing below F_s
      }
    }
    out.push_back(b);
  }
  return out;
}

}  // namespace wetsweep
