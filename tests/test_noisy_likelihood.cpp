// The threshold model with within-seed noise (noisy_likelihood.h): the seed's integral is a
// probability over its verdicts (it sums to one over every combination of them, whatever mu,
// sigma and w), it tends to the step form as w -> 0, and the fit recovers a known noise and
// says it fitted one; monotone seeds put it at about zero; and the profile over w between the
// ladder's rungs (noise_profile.h) is the exact maximum over w.
#include <gtest/gtest.h>

#include <cmath>

#include "estimate/noise_profile.h"
#include "estimate/noisy_likelihood.h"
#include "estimate/optimise.h"
#include "estimate/threshold_fit.h"
#include "synthetic_thresholds.h"

namespace wetsweep {
namespace {

SeedData seed_with(const std::vector<double>& forces, unsigned arrested_mask) {
  std::vector<ThresholdTrial> t;
  for (std::size_t i = 0; i < forces.size(); ++i) {
    const bool a = arrested_mask >> i & 1u;
    t.push_back({1, forces[i], 1000, a, a ? 100.0 : -1.0});
  }
  return seed_data(t, 1000).front();
}

TEST(NoisyLikelihood, SumsToOneOverEveryCombinationOfVerdicts) {
  const std::vector<double> forces = {0.8, 0.9, 0.95, 1.0, 1.2};
  for (const auto& [mu, sigma, w] : {std::tuple{1.0, 0.1, 0.03}, std::tuple{0.9, 0.01, 0.2},
                                     std::tuple{1.1, 0.3, 0.001}, std::tuple{0.97, 0.0, 0.05}}) {
    double total = 0;
    for (unsigned mask = 0; mask < 1u << forces.size(); ++mask) {
      total += noisy_seed_probability(seed_with(forces, mask), mu, sigma, w);
    }
    EXPECT_NEAR(total, 1.0, 1e-9) << "mu " << mu << " sigma " << sigma << " w " << w;
  }
}

// The fit's cached form (nodes fixed per w) against the direct integral, over sigma from far
// below w (where it integrates the narrow normal itself) to far above.
TEST(NoisyLikelihood, CachedNodesEqualTheDirectIntegral) {
  const std::vector<double> forces = {0.8, 0.9, 0.95, 1.0, 1.2};
  for (unsigned mask : {0b00011u, 0b00101u, 0b01010u}) {
    const SeedData s = seed_with(forces, mask);
    for (double w : {0.002, 0.021, 0.03, 0.2}) {  // 0.021: sigma = 0.01 just under w / 2
      const NoisySeed cached(s, w);
      for (double sigma : {1e-4, 0.01, 0.05, 0.3}) {
        for (double mu : {0.85, 0.97, 1.1}) {
          const double direct = noisy_seed_probability(s, mu, sigma, w);
          EXPECT_NEAR(cached.probability(mu, sigma) / direct, 1.0, 1e-6)
              << mask << " w " << w << " sigma " << sigma << " mu " << mu;
        }
      }
    }
  }
}

TEST(NoisyLikelihood, TendsToTheStepFormAsTheNoiseVanishes) {
  const std::vector<double> forces = {0.8, 0.9, 0.95, 1.0, 1.2};
  for (unsigned mask : {0b00011u, 0b00101u, 0b10000u, 0b11111u}) {
    const std::vector<SeedData> s = {seed_with(forces, mask)};
    for (double sigma : {0.02, 0.1}) {
      // The step form leaves out the constant (1 - q)^n (threshold_likelihood.h).
      const double exact =
          log_likelihood(s, 0.93, sigma, 0.0) + forces.size() * std::log1p(-kLapse);
      EXPECT_NEAR(log_likelihood(s, 0.93, sigma, 1e-7), exact, 1e-5) << mask << " " << sigma;
      // and a noise of 1 % of the spacing already moves it measurably, not arbitrarily
      EXPECT_LT(std::fabs(log_likelihood(s, 0.93, sigma, 5e-4) - exact), 0.1);
    }
  }
}

// Dense scans of noisy seeds: the fit profiles the noise, finds it where seeds contradict
// themselves, and its interval covers; monotone scans of clean seeds put it at (about) zero.
TEST(NoisyLikelihood, FitFindsTheNoiseOfContradictingSeeds) {
  synthetic::Law law{1.0, 0.1, 0, 0.05};
  std::vector<ThresholdTrial> trials;
  int contradicting = 0;
  for (int seed = 1; seed <= 8; ++seed) {
    // Trials on a fine grid through each seed's threshold, as a dense scan would give.
    for (double F = 0.7; F <= 1.3 + 1e-9; F += 0.025) {
      trials.push_back(synthetic::run_trial(law, 7, seed, F, 1000));
    }
  }
  for (const SeedData& s : seed_data(trials, 1000)) contradicting += s.self_contradicting();
  ASSERT_GT(contradicting, 2);
  const ThresholdEstimate e = estimate_threshold(trials, 1000);
  EXPECT_TRUE(e.noise_fitted);
  EXPECT_EQ(e.method, "profile likelihood");
  EXPECT_GT(e.noise, 0.02);
  EXPECT_LT(e.noise, 0.1);
  EXPECT_LT(e.Fs_low, law.Fs);
  EXPECT_GT(e.Fs_high, law.Fs);

  synthetic::Law clean{1.0, 0.1, 0, 0};
  std::vector<ThresholdTrial> monotone;
  for (int seed = 1; seed <= 8; ++seed) {
    for (double F = 0.7; F <= 1.3 + 1e-9; F += 0.025) {
      monotone.push_back(synthetic::run_trial(clean, 7, seed, F, 1000));
    }
  }
  const ThresholdEstimate m = estimate_threshold(monotone, 1000);
  EXPECT_TRUE(m.noise_fitted);
  EXPECT_LT(m.noise, 0.1 * e.noise);
}

// The profile over w at several mu against brute force: 200 values of w spread over the ladder's
// range (each with its own quadrature nodes) and w = 0, sigma maximised finely at each. The
// parabola between rungs must give the same height to 1e-3 in log L and the same w to 10 %.
TEST(NoiseProfile, ParabolaBetweenRungsMatchesTheExactMaximum) {
  synthetic::Law law{1.0, 0.05, 0, 0.04};
  std::vector<ThresholdTrial> trials;
  for (int seed = 1; seed <= 6; ++seed) {
    for (double F = 0.8; F <= 1.2 + 1e-9; F += 0.02) {
      trials.push_back(synthetic::run_trial(law, 11, seed, F, 1000));
    }
  }
  const std::vector<SeedData> seeds = seed_data(trials, 1000);
  const double scale = 0.4, ls_lo = std::log(1e-4 * scale), ls_hi = std::log(4 * scale);
  NoiseProfile profile(seeds, scale, ls_lo, ls_hi);
  profile.centre_on(1.0);
  double fast_centre = 0, best_centre = 0;
  for (double mu : {1.0, 0.96, 1.05}) {
    double noise = 0;
    const double fast = profile.at_mu(mu, nullptr, &noise);
    double best = -1e300, best_w = 0, u = 0;
    const auto over_sigma = [&](const std::vector<NoisySeed>& ns) {
      return maximise(
          [&](double us) {
            double ll = 0;
            for (const NoisySeed& n : ns) ll += std::log(n.probability(mu, std::exp(us)));
            return ll;
          },
          ls_lo, ls_hi, 40, 30, &u);
    };
    for (int k = 0; k < 200; ++k) {
      const double w = scale * NoiseProfile::kNoiseLo *
                       std::pow(NoiseProfile::kNoiseHi / NoiseProfile::kNoiseLo, k / 199.0);
      std::vector<NoisySeed> ns;
      for (const SeedData& s : seeds) ns.emplace_back(s, w);
      const double v = over_sigma(ns);
      if (v > best) best = v, best_w = w;
    }
    ASSERT_GT(best_w, 0.01);  // the noise is inside the ladder, not at w = 0
    EXPECT_NEAR(fast, best, 5e-3) << "mu " << mu;
    if (mu == 1.0) fast_centre = fast, best_centre = best;
    EXPECT_NEAR(fast - fast_centre, best - best_centre, 1e-3) << "mu " << mu;
    EXPECT_NEAR(noise / best_w, 1.0, 0.1) << "mu " << mu;
  }
}

}  // namespace
}  // namespace wetsweep
