// The threshold model with within-seed noise (docs/estimating_Fs.md, "Within-seed noise"):
// a packing's verdict is not a step in F. Measured at L = 18 (studies/fs_estimate/NOTES.md),
// verdicts of one packing at 1000 tau contradict each other within 0.5-2 % of its threshold,
// as wide as the spread over seeds, and the constant lapse reads each contradiction as a
// wrong verdict that costs log(1/q) whatever its distance. Here a trial of seed s at force F
// arrests with probability
//   p(theta_s, F) = q + (1 - 2q) Phi((theta_s - F) / w),
// so a contradiction close to theta_s is cheap and a far one costs the lapse, and the seed's
// likelihood is the integral over theta ~ N(mu, sigma) of the product of its trials' p. The
// simulation is deterministic: the same packing at the same force repeats its verdict, so
// only distinct forces count (longest_per_force), and the noise is a seed's non-monotone
// response to F, not a coin tossed per trial. Distinct trajectories of one packing (F_f
// branches, kicked by velocity noise) are distinct trials and each counts.
#pragma once

#include <utility>
#include <vector>

#include "estimate/threshold_likelihood.h"

namespace wetsweep {

// P(the seed's verdicts | mu, sigma, w), w > 0, sigma >= 0. Exact (the step form) far from
// every trial force; Gauss-Legendre within 6 w of one.
double noisy_seed_probability(const SeedData& seed, double mu, double sigma, double noise);

// The same for one w and many (mu, sigma), as a fit asks: the product of the trials' p is
// computed once on fixed nodes (panels of 2 w), and each (mu, sigma) only weighs them by the
// normal. Where sigma < w / 2 those panels cannot resolve the normal and it integrates afresh.
class NoisySeed {
 public:
  NoisySeed(const SeedData& seed, double noise);
  double probability(double mu, double sigma) const;
  double noise() const { return noise_; }

 private:
  SeedData seed_;
  double noise_;
  std::vector<std::pair<double, double>> gaps_;  // [a, b) far from every force, and
  std::vector<double> gap_value_;                // the constant product there
  std::vector<double> node_, node_weight_;       // quadrature nodes, weight * product
};

}  // namespace wetsweep
