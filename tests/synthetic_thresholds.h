// A fake worker for the F_s statistics: no simulation, a threshold per seed drawn from a known
// F_s and sigma, and outcomes and arrest times from a known law. A seed's threshold and a
// trial's outcome are functions of (study, seed, force) alone, as a packing's are of its seed.
//   theta_s = F_s + sigma z_s,  z_s standard normal from (study, seed);
//   at force F < theta_s the trial arrests at t_a = tau F / (theta_s - F) (slower near the
//   threshold), else it flows: so "arrested by T" holds iff F < theta_s T / (tau + T), and the
//   truth at horizon T is F_s(T) = F_s T / (tau + T), sigma(T) = sigma T / (tau + T).
// With within-seed noise w the verdict at F compares F with theta_s + w e(seed, F), e standard
// normal of (study, seed, F): a non-monotone seed, and the same verdict each time at one force,
// as the deterministic simulation gives (noisy_likelihood.h).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "estimate/threshold_trials.h"

namespace wetsweep::synthetic {

struct Law {
  double Fs = 1, sigma = 0.1;
  double tau = 0;    // 0: every arrest at t = 50 (no dependence on the trial length)
  double noise = 0;  // w
  double Fs_at(double T) const { return tau > 0 ? Fs * T / (tau + T) : Fs; }
};

// splitmix64: a well-mixed 64-bit function of its input.
inline std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

inline double unit(std::uint64_t x) {
  return (static_cast<double>(mix(x) >> 11) + 0.5) / 9007199254740992.0;
}

// Standard normal of (study, seed), Box-Muller on two uniforms.
inline double z_of(std::uint64_t study, std::int64_t seed) {
  const std::uint64_t k = mix(study * 1000003ULL + static_cast<std::uint64_t>(seed));
  return std::sqrt(-2 * std::log(unit(k))) * std::cos(2 * std::numbers::pi * unit(k + 1));
}

inline double theta(const Law& law, std::uint64_t study, std::int64_t seed) {
  return law.Fs + law.sigma * z_of(study, seed);
}

inline ThresholdTrial run_trial(const Law& law, std::uint64_t study, std::int64_t seed, double F,
                                double duration) {
  double th = theta(law, study, seed);
  if (law.noise > 0) {
    const auto at_F = static_cast<std::int64_t>(std::llround(F * 1e9));
    th += law.noise * z_of(mix(study ^ 0x5eedULL) + static_cast<std::uint64_t>(seed), at_F);
  }
  ThresholdTrial t{seed, F, duration, false, -1};
  if (F < th) {
    const double ta = law.tau > 0 ? law.tau * F / (th - F) : 50.0;
    if (ta <= duration) {
      t.arrested = true;
      t.arrest_time = ta;
    }
  }
  return t;
}

}  // namespace wetsweep::synthetic
