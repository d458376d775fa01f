// The within-seed noise w (noisy_likelihood.h) as a nuisance of the threshold fit, profiled
// continuously over w >= 0 at every mu (or sigma) the fit asks about. w = 0 is the step model
// (threshold_likelihood.h, its constant (1 - q)^n added back so the two compare); w > 0 runs on
// a ladder of kRungs values from kNoiseLo to kNoiseHi of the forces' scale (ratio 1.25), each
// rung's quadrature nodes built once when first asked for. The whole ladder is tried once, at
// the fit's centre; at any other mu the likelihood is climbed along the ladder from the rung
// best there while it rises (one hump in w near the maximum), and a parabola in log w through
// the best rung and its neighbours gives the maximum between rungs and its height. So w is
// never a grid value, and each mu costs a few rungs.
#pragma once

#include <memory>
#include <vector>

#include "estimate/noisy_likelihood.h"
#include "estimate/threshold_likelihood.h"

namespace wetsweep {

class NoiseProfile {
 public:
  static constexpr int kRungs = 24;
  static constexpr double kNoiseLo = 3e-3, kNoiseHi = 0.5;  // of the force scale

  NoiseProfile(const std::vector<SeedData>& seeds, double scale, double log_sigma_lo,
               double log_sigma_hi);

  // max over sigma and w of log L at mu; *sigma_at and *noise_at receive the maximiser.
  double at_mu(double mu, double* sigma_at = nullptr, double* noise_at = nullptr) const;
  // max over mu in [mu_lo, mu_hi] and w of log L at sigma.
  double at_sigma(double sigma, double mu_lo, double mu_hi) const;
  // Climbs start from the rung best at mu from here on (the fit's maximum, once known).
  void centre_on(double mu);

 private:
  struct Rung {
    double noise = 0;
    std::vector<NoisySeed> seeds;
  };
  const Rung& rung(int k) const;  // k = 0 .. kRungs - 1, built on first use
  double noise_of(int k) const;
  // max over sigma at mu: seeds null for the step model (w = 0), else the seeds at one w.
  double over_sigma(const std::vector<NoisySeed>* seeds, double mu, double* sigma_at) const;
  // The climb: value(k) for k = -1 (w = 0) .. kRungs - 1 from start_, then the parabola
  // through the best rung and its neighbours; returns the maximum and puts its w in *noise_at.
  template <class Value>
  double climb(Value&& value, double* noise_at) const;
  static double rung_log_ratio();

  std::vector<SeedData> seeds_;
  double scale_, log_sigma_lo_, log_sigma_hi_;
  double step_constant_ = 0;  // sum over seeds of n log(1 - q): the step form leaves it out
  int start_ = -1;
  mutable std::vector<std::unique_ptr<Rung>> rungs_;
};

}  // namespace wetsweep
