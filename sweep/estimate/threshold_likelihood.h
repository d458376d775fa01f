// The threshold model's likelihood (docs/estimating_Fs.md, "The model"):
//   theta_s ~ Normal(mu, sigma)  over seeds (packings) of one state point,
//   a trial of seed s at force F arrests iff F < theta_s, except that with a small lapse
//   probability q its verdict is the other one (a non-monotone seed is data, not an error).
// Between two of a seed's sorted trial forces the verdicts it predicts are constant, so a
// seed's likelihood is exact and cheap: sum over those intervals I_j of
//   P(theta in I_j | mu, sigma) * (1-q)^(n - c_j) q^(c_j),   c_j = verdicts contradicting I_j.
// sigma = 0 is a proper limit (every seed at mu), so complete separation is no singularity.
#pragma once

#include <vector>

#include "estimate/threshold_trials.h"

namespace wetsweep {

// The lapse probability q: the chance that a verdict contradicts its seed's threshold. Its size
// decides whether an outlying seed is read as a spread of thresholds or as a wrong verdict, since
// one contradiction costs a seed log(1/q) while a spread costs each seed the log of its bracket's
// probability. Measured on 16 bisection chains at L = 18 (studies/fs_estimate/NOTES.md): with
// q >= 1e-3 the fit explained the one seed bracketed at [0.01, 0.01025] as a wrong verdict and
// gave sigma = 1e-5 against a spread of brackets of about 2e-4; with q = 1e-4 it gave sigma =
// 1.75e-4 [1.1e-4, 2.7e-4]. A non-monotone seed still counts, at that cost.
inline constexpr double kLapse = 1e-4;

// One seed's trials reduced to what the likelihood needs.
struct SeedData {
  std::int64_t seed = 0;
  std::vector<double> cuts;          // the sorted distinct forces f_1 < ... < f_m
  std::vector<int> contradicted;     // c_j for the m + 1 intervals (-inf, f_1), ..., [f_m, inf)
  std::vector<double> lapse_weight;  // (q / (1 - q))^c_j
  std::vector<double> arrested_at;   // the forces it arrested at, and
  std::vector<double> fluid_at;      // those it flowed at (the within-seed noise needs them)
  int trials = 0;
  // No threshold explains every verdict (min_j c_j > 0): the seed contradicts itself.
  bool self_contradicting() const;
};

// The seeds' data at a horizon (trials that cannot answer there are left out); seeds with no
// informative trial are dropped.
std::vector<SeedData> seed_data(const std::vector<ThresholdTrial>& trials, double horizon);

// log L(mu, sigma) summed over seeds, up to a constant; sigma >= 0. With noise w > 0 a trial
// at F arrests with probability q + (1 - 2q) Phi((theta_s - F) / w) (noisy_likelihood.h);
// w = 0 is the step of the exact form above.
double log_likelihood(const std::vector<SeedData>& seeds, double mu, double sigma,
                      double noise = 0);

// Mean and variance of theta_s given its own trials, under (mu, sigma): a mixture of
// truncated normals over the intervals (the design's measure of what a seed still leaves open).
struct Moments {
  double mean = 0, variance = 0;
};
Moments conditional_theta(const SeedData& seed, double mu, double sigma);

// The probability that a new trial of this seed at force F arrests, under (mu, sigma).
double arrest_probability(const SeedData& seed, double F, double mu, double sigma);

// The standard normal's 97.5 % quantile: a 95 % interval is +-kZ975 standard errors.
inline constexpr double kZ975 = 1.959963984540054;

// Standard normal cumulative distribution.
double normal_cdf(double z);
// P(a <= theta < b) for theta ~ N(mu, sigma) (a point mass at mu when sigma = 0), accurate in
// both tails.
double interval_probability(double a, double b, double mu, double sigma);

}  // namespace wetsweep
