#include "estimate/noise_profile.h"

#include <array>
#include <cmath>
#include <limits>

#include "estimate/optimise.h"

namespace wetsweep {
namespace {

double noisy_log_likelihood(const std::vector<NoisySeed>& seeds, double mu, double sigma) {
  double ll = 0;
  for (const NoisySeed& s : seeds) ll += std::log(std::max(s.probability(mu, sigma), 1e-300));
  return ll;
}

std::vector<NoisySeed> seeds_at(const std::vector<SeedData>& seeds, double noise) {
  std::vector<NoisySeed> out;
  out.reserve(seeds.size());
  for (const SeedData& s : seeds) out.emplace_back(s, noise);
  return out;
}

}  // namespace

NoiseProfile::NoiseProfile(const std::vector<SeedData>& seeds, double scale, double log_sigma_lo,
                           double log_sigma_hi)
    : seeds_(seeds), scale_(scale), log_sigma_lo_(log_sigma_lo), log_sigma_hi_(log_sigma_hi),
      rungs_(kRungs) {
  for (const SeedData& s : seeds_) {
    step_constant_ += static_cast<double>(s.arrested_at.size() + s.fluid_at.size()) *
                      std::log1p(-kLapse);
  }
}

double NoiseProfile::rung_log_ratio() { return std::log(kNoiseHi / kNoiseLo) / (kRungs - 1); }

double NoiseProfile::noise_of(int k) const {
  if (k < 0) return 0;
  return scale_ * kNoiseLo * std::exp(k * rung_log_ratio());
}

const NoiseProfile::Rung& NoiseProfile::rung(int k) const {
  if (!rungs_[k]) {
    rungs_[k] = std::make_unique<Rung>();
    rungs_[k]->noise = noise_of(k);
    rungs_[k]->seeds = seeds_at(seeds_, rungs_[k]->noise);
  }
  return *rungs_[k];
}

double NoiseProfile::over_sigma(const std::vector<NoisySeed>* seeds, double mu,
                                double* sigma_at) const {
  double u = 0;
  if (seeds) {
    const double v =
        maximise([&](double us) { return noisy_log_likelihood(*seeds, mu, std::exp(us)); },
                 log_sigma_lo_, log_sigma_hi_, 7, 10, &u);
    if (sigma_at) *sigma_at = std::exp(u);
    return v;
  }
  const double v = maximise([&](double us) { return log_likelihood(seeds_, mu, std::exp(us)); },
                            log_sigma_lo_, log_sigma_hi_, 12, 16, &u);
  const double v0 = log_likelihood(seeds_, mu, 0.0);
  if (sigma_at) *sigma_at = v0 >= v ? 0.0 : std::exp(u);
  return std::max(v, v0) + step_constant_;
}

template <class Value>
double NoiseProfile::climb(Value&& value, double* noise_at) const {
  std::array<double, kRungs + 1> seen;
  seen.fill(std::numeric_limits<double>::quiet_NaN());
  const auto v = [&](int k) {
    double& s = seen[static_cast<std::size_t>(k + 1)];
    if (std::isnan(s)) s = value(k);
    return s;
  };
  int k = start_;
  for (;;) {  // the values rise strictly along the path, so it ends
    const double here = v(k);
    if (k + 1 < kRungs && v(k + 1) > here) {
      ++k;
    } else if (k > -1 && v(k - 1) > here) {
      --k;
    } else {
      break;
    }
  }
  double best = v(k), noise = noise_of(k);
  if (k >= 1 && k + 1 < kRungs) {
    // The vertex of the parabola in log w through rungs k - 1, k, k + 1 (within half a rung of
    // k): where the maximum lies between rungs, and its height. With rungs a factor 1.25 apart
    // the height is a few 1e-3 of log L high (the cubic term), alike at every mu, so the fall
    // from the maximum that the interval reads is right to 1e-3
    // (NoiseProfile.ParabolaBetweenRungsMatchesTheExactMaximum).
    const double a = v(k - 1), b = best, c = v(k + 1), curve = a - 2 * b + c;
    if (curve < 0) {
      const double offset = 0.5 * (a - c) / curve;  // in rungs
      noise *= std::exp(offset * rung_log_ratio());
      best = b - 0.125 * (a - c) * (a - c) / curve;
    }
  }
  if (noise_at) *noise_at = noise;
  return best;
}

double NoiseProfile::at_mu(double mu, double* sigma_at, double* noise_at) const {
  double noise = 0;
  const double best = climb(
      [&](int k) { return over_sigma(k < 0 ? nullptr : &rung(k).seeds, mu, nullptr); }, &noise);
  if (noise_at) *noise_at = noise;
  if (sigma_at) {  // the fit's own point estimates only: a rung built at the vertex's w
    if (noise > 0) {
      const std::vector<NoisySeed> seeds = seeds_at(seeds_, noise);
      over_sigma(&seeds, mu, sigma_at);
    } else {
      over_sigma(nullptr, mu, sigma_at);
    }
  }
  return best;
}

double NoiseProfile::at_sigma(double sigma, double mu_lo, double mu_hi) const {
  double at = 0;
  const auto over_mu = [&](const std::vector<NoisySeed>* seeds) {
    if (seeds) {
      return maximise([&](double mu) { return noisy_log_likelihood(*seeds, mu, sigma); }, mu_lo,
                      mu_hi, 9, 16, &at);
    }
    return maximise([&](double mu) { return log_likelihood(seeds_, mu, sigma); }, mu_lo, mu_hi,
                    17, 24, &at) +
           step_constant_;
  };
  return climb([&](int k) { return over_mu(k < 0 ? nullptr : &rung(k).seeds); }, nullptr);
}

void NoiseProfile::centre_on(double mu) {
  // The whole ladder once, at the fit's centre: near w = 0 the likelihood can dip before its
  // hump (a tiny w still charges far contradictions the lapse), so a climb from w = 0 could stop
  // short of it.
  double best = over_sigma(nullptr, mu, nullptr);
  start_ = -1;
  for (int k = 0; k < kRungs; ++k) {
    const double v = over_sigma(&rung(k).seeds, mu, nullptr);
    if (v > best) best = v, start_ = k;
  }
}

}  // namespace wetsweep
