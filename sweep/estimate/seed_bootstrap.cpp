#include "estimate/seed_bootstrap.h"

#include <map>

namespace wetsweep {

std::vector<ThresholdTrial> resample_seeds(const std::vector<ThresholdTrial>& trials,
                                           std::mt19937_64& rng) {
  std::map<std::int64_t, std::vector<const ThresholdTrial*>> by_seed;
  for (const ThresholdTrial& t : trials) by_seed[t.seed].push_back(&t);
  std::vector<const std::vector<const ThresholdTrial*>*> seeds;
  for (const auto& [seed, ts] : by_seed) seeds.push_back(&ts);
  std::vector<ThresholdTrial> out;
  if (seeds.empty()) return out;
  std::uniform_int_distribution<std::size_t> pick(0, seeds.size() - 1);
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    for (const ThresholdTrial* t : *seeds[pick(rng)]) {
      ThresholdTrial copy = *t;
      copy.seed = static_cast<std::int64_t>(k);
      out.push_back(copy);
    }
  }
  return out;
}

}  // namespace wetsweep
