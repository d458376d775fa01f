// F_s of a state point as an estimate over all its protocol-I trials (docs/estimating_Fs.md):
// the threshold model of threshold_likelihood.h fitted by maximum likelihood, F_s = mu with a
// 95 % profile-likelihood interval whose cutoff is calibrated to the number of seeds n (the
// cutoff that makes the profile interval of a normal mean the Student-t interval when the
// thresholds are seen exactly: n log(1 + t^2_{n-1} / (n - 1)), 3.84 as n grows), and sigma with
// its own profile interval (cutoff 3.84). The interval narrows with seeds, not with trials of
// one seed: more trials of one seed only pin that seed's theta_s.
#pragma once

#include <string>
#include <vector>

#include "estimate/threshold_trials.h"

namespace wetsweep {

struct ThresholdEstimate {
  double horizon = 0;  // tau: verdicts "arrested by T"
  int seeds = 0, trials = 0;
  std::vector<SeedBracket> brackets;
  // "profile likelihood" (or "reference posterior") when fitted. When the fit is degenerate
  // (one seed, no arrested or no fluid verdict, complete separation, an interval the data leave
  // open), F_s is the mean of the two-sided brackets' midpoints and `note` says why; its
  // interval is then "bracketed t" (kBracketedTMethod: Student's t over the seeds widened to
  // every placement of each threshold in its bracket, bracketed_t.h) where two or more seeds
  // are bracketed on both sides, else "brackets": their hull (one seed: its bracket).
  std::string method;
  std::string note;
  bool has_estimate = false;  // false: not even a bracket (note says what is known)
  // True for a 95 % interval of the population's F_s: a fitted model's, or the bracketed t. A
  // "brackets" hull is not one, and no consumer may weigh or draw it as one.
  bool statistical = false;
  double Fs = 0, Fs_low = 0, Fs_high = 0;
  bool has_sigma = false;                           // fitted only
  double sigma = 0, sigma_low = 0, sigma_high = 0;  // sigma_high may be +inf (unbounded)
  // The within-seed noise w (noisy_likelihood.h), profiled wherever a seed was tried more than
  // once (noise_fitted; w may come out 0, the step model); not fitted for single trials per
  // packing (one verdict or one ramp bracket each), where w and sigma are one spread.
  bool noise_fitted = false;
  double noise = 0;
};

inline constexpr const char* kBracketedTMethod = "bracketed t";

struct FitOptions {
  bool sigma_interval = true;  // the design's many fits need only F_s's interval
  // Profile the within-seed noise w wherever the data can tell it from sigma (noise_profile.h);
  // false: the step model with the constant lapse alone (for comparing the two,
  // studies/fs_estimate/NOTES.md).
  bool within_seed_noise = true;
  // Ramp brackets: a trajectory's two trials (the last step it stayed arrested at, the first it
  // flowed at) are one observation of its threshold, so w is told from sigma only where a
  // packing has a second trajectory (F_f branches). Otherwise every trial is a restart of its
  // packing, and a seed with trials at two forces tells it.
  bool one_bracket_per_trajectory = false;
  // What the threshold is called in the notes: "F_s", or "F_f" for ramp-up brackets (the same
  // model: arrested below a packing's threshold, fluid above it).
  const char* quantity = "F_s";
};

ThresholdEstimate estimate_threshold(const std::vector<ThresholdTrial>& trials, double horizon,
                                     const FitOptions& options = {});

// The profile-likelihood cutoff for F_s at n seeds (infinite for n < 2).
double likelihood_cutoff(int seeds);
// The same at a non-integer n (t's degrees of freedom interpolated linearly): for trials that
// each say less than an exact threshold, n is the number of exact thresholds that would say as
// much of the spread (single_trial_seeds below).
double likelihood_cutoff(double seeds);
// Where every seed has one informative trial (one trial per fresh packing, as the design
// runs): the exact thresholds worth of what the trials tell of s, I_ss s^2 / 2 at the fit
// (an exact threshold tells 2 / s^2 of s, a binary verdict at z = +-1.138 about a quarter of it).
double single_trial_seeds(const std::vector<ThresholdTrial>& trials, double horizon, double mu,
                          double s);
// Student t quantile t_{0.975, df}.
double student_t975(int df);

// F_s against trial length: estimates at T_max/8, /4, /2 and T_max (T_max the longest trial),
// where the trials of at least two seeds give an estimate (T_max always, with its note).
struct HorizonEstimates {
  double T_max = 0;
  std::vector<ThresholdEstimate> at;  // in increasing T; the last is at T_max if present
  // The estimate a point reports: at the longest T with a 95 % interval (else the longest
  // with an estimate, else T_max). Where only extended trials reach T_max (a fluid trial below
  // an arrest, run on at twice its length), every other fluid verdict is censored there and
  // T_max gives no interval; the study's answer is then at the trials' own length, and the
  // extensions show in F_s(T).
  std::size_t headline = 0;
  // False when F_s(T) and F_s(T/2) differ by more than half F_s(T)'s interval, T the headline's.
  bool converged = true;
  std::string convergence_note;
};
HorizonEstimates estimate_over_horizons(const std::vector<ThresholdTrial>& trials,
                                        const FitOptions& options = {});

}  // namespace wetsweep
