#include "estimate/threshold_likelihood.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "estimate/noisy_likelihood.h"

namespace wetsweep {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double normal_pdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi); }

// The interval bounds of seed k's interval j.
double lower(const SeedData& s, std::size_t j) { return j == 0 ? -kInf : s.cuts[j - 1]; }
double upper(const SeedData& s, std::size_t j) { return j == s.cuts.size() ? kInf : s.cuts[j]; }

// The lapse's odds per contradicted verdict.
double lapse_odds() { return kLapse / (1 - kLapse); }

// Mean and variance of N(mu, sigma) truncated to [a, b) (a point mass at mu when sigma = 0).
Moments truncated(double a, double b, double mu, double sigma) {
  if (sigma <= 0) return {mu, 0};
  const double za = (a - mu) / sigma, zb = (b - mu) / sigma;
  const double z = interval_probability(a, b, mu, sigma);
  if (!(z > 1e-300)) {  // numerically empty: the nearer end
    const double x =
        std::isfinite(a) && (!std::isfinite(b) || std::fabs(za) < std::fabs(zb)) ? a : b;
    return {x, 0};
  }
  const double pa = std::isfinite(za) ? normal_pdf(za) : 0,
               pb = std::isfinite(zb) ? normal_pdf(zb) : 0;
  const double ta = std::isfinite(za) ? za * pa : 0, tb = std::isfinite(zb) ? zb * pb : 0;
  const double shift = (pa - pb) / z;
  Moments m;
  m.mean = mu + sigma * shift;
  m.variance = std::max(0.0, sigma * sigma * (1 + (ta - tb) / z - shift * shift));
  return m;
}

// The weights of a seed's intervals given its trials (normalised), or all zero if none counts.
std::vector<double> interval_weights(const SeedData& s, double mu, double sigma) {
  std::vector<double> w(s.contradicted.size());
  double total = 0;
  for (std::size_t j = 0; j < w.size(); ++j) {
    w[j] = interval_probability(lower(s, j), upper(s, j), mu, sigma) * s.lapse_weight[j];
    total += w[j];
  }
  if (total > 0)
    for (double& x : w) x /= total;
  return w;
}

}  // namespace

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

double interval_probability(double a, double b, double mu, double sigma) {
  if (sigma <= 0) return (mu >= a && mu < b) ? 1.0 : 0.0;
  const double za = (a - mu) / sigma, zb = (b - mu) / sigma;
  if (za > 0) return normal_cdf(-za) - normal_cdf(-zb);
  return normal_cdf(zb) - normal_cdf(za);
}

std::vector<SeedData> seed_data(const std::vector<ThresholdTrial>& trials, double horizon) {
  std::map<std::int64_t, std::vector<std::pair<double, bool>>> verdicts;  // (F, arrested)
  for (const ThresholdTrial& t : longest_per_force(trials)) {
    const Outcome o = outcome_at(t, horizon);
    if (o != Outcome::kCensored) verdicts[t.seed].push_back({t.F, o == Outcome::kArrested});
  }
  std::vector<SeedData> out;
  for (auto& [seed, v] : verdicts) {
    SeedData s;
    s.seed = seed;
    s.trials = static_cast<int>(v.size());
    for (const auto& [f, a] : v) {
      s.cuts.push_back(f);
      (a ? s.arrested_at : s.fluid_at).push_back(f);
    }
    std::sort(s.cuts.begin(), s.cuts.end());
    s.cuts.erase(std::unique(s.cuts.begin(), s.cuts.end()), s.cuts.end());
    // theta in interval j = [f_j, f_{j+1}): forces f_1..f_j lie below theta (they should
    // arrest), the rest at or above it (they should flow).
    for (std::size_t j = 0; j <= s.cuts.size(); ++j) {
      int c = 0;
      for (const auto& [f, arrested] : v) {
        const bool below = j > 0 && f <= s.cuts[j - 1];
        c += below != arrested;
      }
      s.contradicted.push_back(c);
      s.lapse_weight.push_back(std::pow(lapse_odds(), c));
    }
    out.push_back(std::move(s));
  }
  return out;
}

bool SeedData::self_contradicting() const {
  return !contradicted.empty() && *std::min_element(contradicted.begin(), contradicted.end()) > 0;
}

double log_likelihood(const std::vector<SeedData>& seeds, double mu, double sigma, double noise) {
  if (noise > 0) {
    double ll = 0;
    for (const SeedData& s : seeds) {
      ll += std::log(std::max(noisy_seed_probability(s, mu, sigma, noise), 1e-300));
    }
    return ll;
  }
  // One erfc per cut: the tail that is small there (Phi below mu, 1 - Phi above), so that each
  // interval's probability is a difference of like tails and keeps its digits.
  double ll = 0;
  std::vector<double> tail;
  for (const SeedData& s : seeds) {
    double sum = 0;
    if (sigma <= 0) {
      for (std::size_t j = 0; j < s.lapse_weight.size(); ++j) {
        if (mu >= lower(s, j) && mu < upper(s, j)) sum = s.lapse_weight[j];
      }
    } else {
      const std::size_t m = s.cuts.size();
      tail.resize(m);
      for (std::size_t k = 0; k < m; ++k) {
        const double z = (s.cuts[k] - mu) / sigma;
        tail[k] = normal_cdf(-std::fabs(z));  // Phi(z) if z < 0, else 1 - Phi(z)
      }
      auto cdf = [&](std::size_t k) { return s.cuts[k] < mu ? tail[k] : 1 - tail[k]; };
      for (std::size_t j = 0; j <= m; ++j) {
        double p;
        if (j == 0) {
          p = cdf(0);
        } else if (j == m) {
          p = s.cuts[m - 1] >= mu ? tail[m - 1] : 1 - tail[m - 1];
        } else if (s.cuts[j - 1] >= mu) {  // both ends above mu: difference of upper tails
          p = tail[j - 1] - tail[j];
        } else if (s.cuts[j] < mu) {  // both below: difference of lower tails
          p = tail[j] - tail[j - 1];
        } else {
          p = 1 - tail[j] - tail[j - 1];
        }
        sum += std::max(p, 0.0) * s.lapse_weight[j];
      }
    }
    ll += std::log(std::max(sum, 1e-300));
  }
  return ll;
}

Moments conditional_theta(const SeedData& s, double mu, double sigma) {
  const std::vector<double> w = interval_weights(s, mu, sigma);
  double mean = 0, second = 0;
  for (std::size_t j = 0; j < w.size(); ++j) {
    if (w[j] <= 0) continue;
    const Moments m = truncated(lower(s, j), upper(s, j), mu, sigma);
    mean += w[j] * m.mean;
    second += w[j] * (m.variance + m.mean * m.mean);
  }
  return {mean, std::max(0.0, second - mean * mean)};
}

double arrest_probability(const SeedData& s, double F, double mu, double sigma) {
  const std::vector<double> w = interval_weights(s, mu, sigma);
  double above = 0;  // P(theta > F | the seed's trials)
  for (std::size_t j = 0; j < w.size(); ++j) {
    if (w[j] <= 0) continue;
    const double a = lower(s, j), b = upper(s, j);
    if (F <= a) {
      above += w[j];
    } else if (F < b) {
      const double z = interval_probability(a, b, mu, sigma);
      if (z > 0) above += w[j] * interval_probability(F, b, mu, sigma) / z;
    }
  }
  return above * (1 - kLapse) + (1 - above) * kLapse;
}

}  // namespace wetsweep
