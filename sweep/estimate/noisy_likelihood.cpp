// The seed's integral split where its integrand is known: farther than kReach w from every
// trial force each Phi is 0 or 1 to 1e-9 (well below the lapse q), the product of the trials'
// p is the step form's constant and the integral is a normal interval probability; within
// kReach w of a force it is summed by 8-point Gauss-Legendre on panels no wider than 2 w and
// 2 sigma, so both a sharp step (w << sigma) and a narrow normal (sigma << w) are resolved.
#include "estimate/noisy_likelihood.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace wetsweep {
namespace {

constexpr double kReach = 6.0;  // Phi(-6) = 1e-9
constexpr double kInf = std::numeric_limits<double>::infinity();

// 8-point Gauss-Legendre on [-1, 1]: nodes +-x_k, weights w_k.
constexpr std::array<double, 4> kNode = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                         0.9602898564975363};
constexpr std::array<double, 4> kWeight = {0.3626837833783620, 0.3137066458778873,
                                           0.2223810344533745, 0.1012285362903763};

// The 8-point Gauss-Legendre nodes of `panels` equal panels of [a, b]: f(theta, w) at each,
// w the node's weight on [-1, 1]; returns the half-width of a panel, the factor of the sum.
template <class F>
double gauss_legendre(double a, double b, int panels, F&& f) {
  const double h = (b - a) / panels;
  for (int k = 0; k < panels; ++k) {
    const double centre = a + (k + 0.5) * h;
    for (std::size_t i = 0; i < kNode.size(); ++i) {
      for (double sign : {-1.0, 1.0}) f(centre + sign * kNode[i] * 0.5 * h, kWeight[i]);
    }
  }
  return 0.5 * h;
}

// 10-point Gauss-Hermite (weight exp(-x^2)) on (-inf, inf): nodes +-x_k, weights w_k.
constexpr std::array<double, 5> kHermiteNode = {0.3429013272237046, 1.0366108297895137,
                                                1.7566836492998818, 2.5327316742327897,
                                                3.4361591188377376};
constexpr std::array<double, 5> kHermiteWeight = {0.6108626337353258, 0.2401386110823147,
                                                  0.03387439445548106, 0.0013436457467812327,
                                                  7.640432855232621e-06};

// The product of the trials' p at theta.
double verdicts_probability(const SeedData& s, double theta, double noise) {
  double p = 1;
  for (double f : s.arrested_at) p *= kLapse + (1 - 2 * kLapse) * normal_cdf((theta - f) / noise);
  for (double f : s.fluid_at) p *= kLapse + (1 - 2 * kLapse) * normal_cdf((f - theta) / noise);
  return p;
}

// The same far from every force: (1 - q)^(n - c) q^c with c the verdicts theta contradicts.
double step_probability(const SeedData& s, double theta) {
  int c = 0;
  for (double f : s.arrested_at) c += !(f < theta);
  for (double f : s.fluid_at) c += f < theta;
  const int n = static_cast<int>(s.arrested_at.size() + s.fluid_at.size());
  return std::pow(1 - kLapse, n - c) * std::pow(kLapse, c);
}

double normal_density(double theta, double mu, double sigma) {
  const double z = (theta - mu) / sigma;
  return std::exp(-0.5 * z * z) / (sigma * std::sqrt(2 * std::numbers::pi));
}

// The integral of N(theta; mu, sigma) prod p over [a, b], a window near the forces.
double window_integral(const SeedData& s, double a, double b, double mu, double sigma,
                       double noise) {
  a = std::max(a, mu - 12 * sigma);  // beyond, the normal adds below 1e-32 of its mass
  b = std::min(b, mu + 12 * sigma);
  if (!(b > a)) return 0;
  const double width = 2 * std::min(noise, sigma);
  const int panels = std::max(1, static_cast<int>(std::ceil((b - a) / width)));
  double sum = 0;
  const double half = gauss_legendre(a, b, panels, [&](double theta, double w) {
    sum += w * normal_density(theta, mu, sigma) * verdicts_probability(s, theta, noise);
  });
  return half * sum;
}

// The windows [f - reach, f + reach] around the sorted forces, merged where they overlap.
std::vector<std::pair<double, double>> windows_of(const SeedData& s, double noise) {
  std::vector<std::pair<double, double>> windows;
  const double reach = kReach * noise;
  for (double f : s.cuts) {
    if (!windows.empty() && f - reach <= windows.back().second) {
      windows.back().second = f + reach;
    } else {
      windows.push_back({f - reach, f + reach});
    }
  }
  return windows;
}

// The gaps between the windows (from -inf to +inf), each with a theta inside it.
void gaps_of(const SeedData& s, const std::vector<std::pair<double, double>>& windows,
             std::vector<std::pair<double, double>>& gaps, std::vector<double>& value) {
  double from = -kInf;
  for (const auto& [a, b] : windows) {
    gaps.push_back({from, a});
    value.push_back(step_probability(s, std::isfinite(from) ? 0.5 * (from + a) : a));
    from = b;
  }
  gaps.push_back({from, kInf});
  value.push_back(step_probability(s, from));
}

}  // namespace

double noisy_seed_probability(const SeedData& s, double mu, double sigma, double noise) {
  if (sigma <= 0) return verdicts_probability(s, mu, noise);
  const auto windows = windows_of(s, noise);
  std::vector<std::pair<double, double>> gaps;
  std::vector<double> value;
  gaps_of(s, windows, gaps, value);
  double total = 0;
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    total += interval_probability(gaps[k].first, gaps[k].second, mu, sigma) * value[k];
  }
  for (const auto& [a, b] : windows) total += window_integral(s, a, b, mu, sigma, noise);
  return total;
}

NoisySeed::NoisySeed(const SeedData& seed, double noise) : seed_(seed), noise_(noise) {
  const auto windows = windows_of(seed_, noise_);
  gaps_of(seed_, windows, gaps_, gap_value_);
  for (const auto& [a, b] : windows) {
    const int panels = std::max(1, static_cast<int>(std::ceil((b - a) / (2 * noise_))));
    const double half = 0.5 * (b - a) / panels;
    gauss_legendre(a, b, panels, [&](double theta, double w) {
      node_.push_back(theta);
      node_weight_.push_back(half * w * verdicts_probability(seed_, theta, noise_));
    });
  }
}

double NoisySeed::probability(double mu, double sigma) const {
  if (sigma <= 0) return verdicts_probability(seed_, mu, noise_);
  if (sigma < 0.5 * noise_) {
    // The normal is narrower than any step of the product, which is smooth on the scale w >
    // 2 sigma across it: Gauss-Hermite integrates the normal's weight exactly, so 10 nodes do
    // what 64 Gauss-Legendre nodes did (CachedNodesEqualTheDirectIntegral holds both to 1e-6).
    double sum = 0;
    const double spread = std::numbers::sqrt2 * sigma;
    for (std::size_t i = 0; i < kHermiteNode.size(); ++i) {
      sum += kHermiteWeight[i] * (verdicts_probability(seed_, mu + spread * kHermiteNode[i], noise_) +
                                  verdicts_probability(seed_, mu - spread * kHermiteNode[i], noise_));
    }
    return sum / std::sqrt(std::numbers::pi);
  }
  double total = 0;
  for (std::size_t k = 0; k < gaps_.size(); ++k) {
    total += interval_probability(gaps_[k].first, gaps_[k].second, mu, sigma) * gap_value_[k];
  }
  const double inv = 1 / sigma, norm = inv / std::sqrt(2 * std::numbers::pi);
  for (std::size_t k = 0; k < node_.size(); ++k) {
    const double z = (node_[k] - mu) * inv;
    if (std::fabs(z) < 12) total += node_weight_[k] * norm * std::exp(-0.5 * z * z);
  }
  return total;
}

}  // namespace wetsweep
