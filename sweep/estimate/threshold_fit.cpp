// Maximum likelihood for the threshold model: the profile over sigma at each mu, its maximum,
// and the interval where twice the loss stays within the cutoff. The likelihood may be flat
// over a range of mu (every seed compatible with one threshold: sigma -> 0); F_s is then that
// plateau's middle and the interval holds the plateau, so it is never narrower than the
// brackets the seeds share.
#include "estimate/threshold_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "estimate/bracketed_t.h"
#include "estimate/noise_profile.h"
#include "estimate/probit_information.h"
#include "estimate/reference_posterior.h"
#include "estimate/optimise.h"
#include "estimate/threshold_likelihood.h"

namespace wetsweep {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kChi2_1 = 3.841458820694124;  // 95 % of chi-square with one degree of freedom

struct Problem {
  std::vector<SeedData> seeds;
  double scale = 1;  // of the forces tried
  double lo_force = 0, hi_force = 0;
  double log_sigma_lo = 0, log_sigma_hi = 0;
  // The within-seed noise w, profiled continuously beside sigma wherever a seed has trials at
  // two forces or more (noise_profile.h); null: the step model alone (single trials, where w
  // and sigma are one spread s, or FitOptions::within_seed_noise off).
  std::unique_ptr<NoiseProfile> noise;
};

// max over the nuisance parameters (sigma, and w when fitted) of log L at mu; *sigma_at and
// *noise_at receive the maximiser.
double profile_mu(const Problem& p, double mu, double* sigma_at = nullptr,
                  double* noise_at = nullptr) {
  if (p.noise) return p.noise->at_mu(mu, sigma_at, noise_at);
  double u = 0;
  const double v = maximise([&](double us) { return log_likelihood(p.seeds, mu, std::exp(us)); },
                            p.log_sigma_lo, p.log_sigma_hi, 12, 16, &u);
  const double v0 = log_likelihood(p.seeds, mu, 0.0);
  if (sigma_at) *sigma_at = v0 >= v ? 0.0 : std::exp(u);
  if (noise_at) *noise_at = 0;
  return std::max(v, v0);
}

double profile_sigma(const Problem& p, double sigma, double mu_hint) {
  double at = 0;
  const double half = 2 * p.scale;
  if (p.noise) return p.noise->at_sigma(sigma, mu_hint - half, mu_hint + half);
  return maximise([&](double mu) { return log_likelihood(p.seeds, mu, sigma); }, mu_hint - half,
                  mu_hint + half, 17, 24, &at);
}

// Whether some seed says more than one thing of its threshold: trials at two forces (each a
// restart of the packing), or, for ramp brackets, two trajectories.
bool tried_twice(const std::vector<ThresholdTrial>& trials, double horizon, bool by_trajectory) {
  std::map<std::int64_t, std::set<double>> seen;
  for (const ThresholdTrial& t : longest_per_force(trials)) {
    if (outcome_at(t, horizon) == Outcome::kCensored) continue;
    std::set<double>& s = seen[t.seed];
    s.insert(by_trajectory ? t.trajectory : t.F);
    if (s.size() >= 2) return true;
  }
  return false;
}

// Where the model cannot be fitted: F_s is the mean of the two-sided brackets' midpoints. With
// two or more seeds, every one bracketed on both sides and none contradicting itself, the
// interval is Student's t widened over the brackets (bracketed_t.h): a 95 % interval that
// counts the seeds, as wide as the spread the brackets cannot exclude. Otherwise (one seed, a
// seed bracketed on one side only, a seed that contradicts itself) the hull of the brackets,
// which is no statistical interval.
void fall_back_to_brackets(ThresholdEstimate& e, const std::string& why) {
  e.method = "brackets";
  e.note = why;
  double sum = 0, lo = kInf, hi = -kInf;
  int n = 0, one_sided = 0, contradicting = 0;
  for (const SeedBracket& b : e.brackets) {
    contradicting += b.non_monotone > 0;
    if (!b.two_sided()) {
      one_sided += std::isfinite(b.low) || std::isfinite(b.high);
      continue;
    }
    sum += 0.5 * (b.low + b.high);
    lo = std::min(lo, b.low);
    hi = std::max(hi, b.high);
    ++n;
  }
  e.has_estimate = n > 0;
  if (n == 0) return;
  e.Fs = sum / n;
  e.Fs_low = lo;
  e.Fs_high = hi;
  if (n < 2) return;
  if (one_sided > 0 || contradicting > 0) {
    e.note += fmt::format(
        "; no interval over the seeds: {}", one_sided > 0
            ? fmt::format("{} seed(s) bracketed on one side only leave it open", one_sided)
            : fmt::format("{} seed(s) contradict themselves, so a bracket may miss its threshold",
                          contradicting));
    return;
  }
  const BracketedT t = bracketed_t_interval(e.brackets);
  e.method = kBracketedTMethod;
  e.statistical = true;
  e.Fs_low = std::max(0.0, t.low);  // a force amplitude is not negative
  e.Fs_high = t.high;
  if (!t.exact)
    e.note += fmt::format("; over {} seeds the interval's ends are outer bounds (exact up to {})",
                          t.seeds, kBracketedTExactSeeds);
}

}  // namespace

double student_t975(int df) {
  static constexpr std::array<double, 30> kTable = {
      12.706205, 4.302653, 3.182446, 2.776445, 2.570582, 2.446912, 2.364624, 2.306004,
      2.262157,  2.228139, 2.200985, 2.178813, 2.160369, 2.144787, 2.131450, 2.119905,
      2.109816,  2.100922, 2.093024, 2.085963, 2.079614, 2.073873, 2.068658, 2.063899,
      2.059539,  2.055529, 2.051831, 2.048407, 2.045230, 2.042272};
  if (df < 1) return kInf;
  if (df <= 30) return kTable[df - 1];
  const double z = kZ975, v = df;  // Cornish-Fisher expansion beyond the table
  return z + (z * z * z + z) / (4 * v) +
         (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * v * v);
}

double likelihood_cutoff(int seeds) {
  if (seeds < 2) return kInf;
  const double t = student_t975(seeds - 1);
  return seeds * std::log1p(t * t / (seeds - 1));
}

double likelihood_cutoff(double seeds) {
  if (!(seeds >= 2)) return kInf;
  const double df = seeds - 1;
  const int lo = static_cast<int>(df);
  const double t = student_t975(lo) + (df - lo) * (student_t975(lo + 1) - student_t975(lo));
  return seeds * std::log1p(t * t / df);
}

double single_trial_seeds(const std::vector<ThresholdTrial>& trials, double horizon, double mu,
                          double s) {
  std::vector<double> forces;
  for (const ThresholdTrial& t : longest_per_force(trials)) {
    if (outcome_at(t, horizon) != Outcome::kCensored) forces.push_back(t.F);
  }
  if (!(s > 0)) return 0;
  return probit_information(forces, mu, s).s_s * s * s / 2;
}

ThresholdEstimate estimate_threshold(const std::vector<ThresholdTrial>& trials, double horizon,
                                     const FitOptions& options) {
  ThresholdEstimate e;
  e.horizon = horizon;
  e.brackets = seed_brackets(trials, horizon);
  Problem p;
  p.seeds = seed_data(trials, horizon);
  e.seeds = static_cast<int>(p.seeds.size());
  bool any_arrested = false, any_fluid = false;
  p.lo_force = kInf;
  p.hi_force = -kInf;
  for (const SeedBracket& b : e.brackets) {
    e.trials += b.trials;
    any_arrested |= std::isfinite(b.low);
    any_fluid |= std::isfinite(b.high) || b.non_monotone > 0;
  }
  for (const SeedData& s : p.seeds) {
    p.lo_force = std::min(p.lo_force, s.cuts.front());
    p.hi_force = std::max(p.hi_force, s.cuts.back());
  }
  if (e.seeds == 0) {
    e.method = "brackets";
    e.note = fmt::format("no trial answers at T = {:g} tau", horizon);
    return e;
  }
  if (!any_arrested || !any_fluid) {
    e.method = "brackets";
    e.note = !any_arrested ? fmt::format("every trial flowed: {} < {:.6g}", options.quantity, p.lo_force)
                           : fmt::format("every trial arrested: {} > {:.6g}", options.quantity, p.hi_force);
    return e;
  }
  if (e.seeds == 1) {
    fall_back_to_brackets(
        e, fmt::format("one seed (seed {}): its bracket is that packing's threshold, not an "
                       "interval for the population's {} (which needs two or more seeds)",
                       e.brackets.front().seed, options.quantity));
    return e;
  }
  // Complete separation: every arrested verdict lies below every fluid one, over all seeds.
  // Then sigma -> 0 explains everything and the likelihood cannot bound the seeds' spread;
  // its interval would be the gap, however few the seeds (Neyer's test runs on to overlap).
  // Quasi-complete separation too: an arrested and a fluid verdict at the same force and none
  // beyond each other (a tie) is explained by sigma -> 0 with the threshold at that force, and
  // the fit's interval then shrinks to nothing around it.
  double top_arrested = -kInf, bottom_fluid = kInf;
  for (const ThresholdTrial& t : longest_per_force(trials)) {
    const Outcome o = outcome_at(t, horizon);
    if (o == Outcome::kArrested) top_arrested = std::max(top_arrested, t.F);
    if (o == Outcome::kFluid) bottom_fluid = std::min(bottom_fluid, t.F);
  }
  if (top_arrested < bottom_fluid) {
    fall_back_to_brackets(
        e, fmt::format("complete separation (every arrested force <= {:.6g} < every fluid force "
                       "from {:.6g}): the model cannot resolve the spread over seeds",
                       top_arrested, bottom_fluid));
    return e;
  }
  if (top_arrested == bottom_fluid) {
    fall_back_to_brackets(
        e, fmt::format("quasi-complete separation (arrested and fluid verdicts meet only at F = "
                       "{:.6g}): the model cannot resolve the spread over seeds",
                       top_arrested));
    return e;
  }
  p.scale = std::max(p.hi_force - p.lo_force, 0.05 * std::fabs(p.hi_force));
  p.log_sigma_lo = std::log(1e-4 * p.scale);
  p.log_sigma_hi = std::log(4 * p.scale);
  const auto prof = [&](double mu) { return profile_mu(p, mu); };
  double mu_hat = 0;
  const bool repeated = tried_twice(trials, horizon, options.one_bracket_per_trajectory);
  if (options.within_seed_noise && repeated) {
    // Where to start the climbs in w: the rung best at the step model's maximum (cheap).
    maximise(prof, p.lo_force - p.scale, p.hi_force + p.scale, 25, 30, &mu_hat);
    p.noise = std::make_unique<NoiseProfile>(p.seeds, p.scale, p.log_sigma_lo, p.log_sigma_hi);
    p.noise->centre_on(mu_hat);
  }
  const int halvings = p.noise ? 12 : 26;  // the noisy profile is costlier; 2^-12 is plenty

  // The maximum over mu, then the plateau around it (flat where sigma -> 0 fits every seed).
  // With w profiled, first within a quarter of the forces' span of the step model's maximum
  // (the two lie close; the noisy profile costs ten times more per mu), and over the whole
  // range only if the maximum sits at that window's edge.
  double ll_max = 0;
  if (p.noise) {
    const double centre = mu_hat, quarter = 0.25 * p.scale;
    ll_max = maximise(prof, centre - quarter, centre + quarter, 7, 16, &mu_hat);
    if (std::fabs(mu_hat - centre) > 0.95 * quarter) {
      ll_max = maximise(prof, p.lo_force - p.scale, p.hi_force + p.scale, 15, 20, &mu_hat);
    }
  } else {
    ll_max = maximise(prof, p.lo_force - p.scale, p.hi_force + p.scale, 25, 30, &mu_hat);
  }
  const double step = 0.05 * p.scale;
  double sigma_hat = 0;
  profile_mu(p, mu_hat, &sigma_hat);
  if (sigma_hat < 1e-3 * p.scale) {  // a plateau is possible only where sigma -> 0 fits
    const double flat = ll_max - 1e-7;
    const double plateau_lo = crossing(prof, mu_hat, -1, step, flat);
    const double plateau_hi = crossing(prof, mu_hat, +1, step, flat);
    if (std::isfinite(plateau_lo) && std::isfinite(plateau_hi)) {
      mu_hat = 0.5 * (plateau_lo + plateau_hi);
    }
  }

  // One trial per packing: each verdict says less of the spread than an exact threshold. The
  // trials must be worth at least two exact thresholds of it, and the interval is the reference
  // posterior's (reference_posterior.h), which covers as stated where the profile likelihood
  // with the seed count's cutoff did not (studies/fs_estimate/NOTES.md).
  const bool single_trials =
      std::all_of(p.seeds.begin(), p.seeds.end(), [](const SeedData& d) { return d.trials == 1; });
  double low = 0, high = 0;
  if (single_trials) {
    double s_hat = 0;
    profile_mu(p, mu_hat, &s_hat);
    const double worth = single_trial_seeds(trials, horizon, mu_hat, s_hat);
    if (worth < 2) {
      fall_back_to_brackets(
          e, fmt::format("the {} single trials say too little of the spread over packings "
                         "(worth {:.2g} exact thresholds, 2 needed) to give {} an interval",
                         e.seeds, worth, options.quantity));
      return e;
    }
    const PosteriorInterval post =
        reference_posterior_interval(p.seeds, p.lo_force, p.hi_force, kSingleTrialLevel);
    low = post.low;
    high = post.high;
    e.method = "reference posterior";
  } else {
    const double level = ll_max - 0.5 * likelihood_cutoff(e.seeds);
    low = crossing(prof, mu_hat, -1, step, level, halvings);
    high = crossing(prof, mu_hat, +1, step, level, halvings);
    if (!std::isfinite(low) || !std::isfinite(high)) {
      fall_back_to_brackets(
          e, fmt::format("the likelihood leaves {} open on the {} side",
                         options.quantity, std::isfinite(low) ? "upper" : "lower"));
      return e;
    }
    e.method = "profile likelihood";
  }
  e.has_estimate = true;
  e.statistical = true;
  e.Fs = mu_hat;
  if (low < 0) {
    // A force amplitude is not negative; the seeds' normal reaches below 0 where few seeds
    // leave it wide (two seeds: t with one degree of freedom). Every value cut off is one
    // that F_s cannot take, so what the interval covers is unchanged.
    low = 0;
    e.note = "the interval's lower end is cut at F = 0 (the seeds' normal reaches below it)";
  }
  e.Fs_low = low;
  e.Fs_high = high;
  profile_mu(p, mu_hat, &e.sigma, &e.noise);
  e.has_sigma = true;
  e.noise_fitted = p.noise != nullptr;
  if (options.sigma_interval) {
    // In log sigma; a lower end at the search floor is sigma = 0, an upper one at the ceiling
    // is unbounded.
    const double s_level = ll_max - 0.5 * kChi2_1;
    const auto prof_s = [&](double u) { return profile_sigma(p, std::exp(u), mu_hat); };
    const double u_hat = std::log(std::max(e.sigma, std::exp(p.log_sigma_lo)));
    const double u_step = 0.25;
    const double u_lo = crossing(prof_s, u_hat, -1, u_step, s_level, halvings);
    const double u_hi = crossing(prof_s, u_hat, +1, u_step, s_level, halvings);
    e.sigma_low = !std::isfinite(u_lo) || u_lo <= p.log_sigma_lo ? 0.0 : std::exp(u_lo);
    e.sigma_high = !std::isfinite(u_hi) || u_hi >= p.log_sigma_hi ? kInf : std::exp(u_hi);
  } else {
    e.sigma_low = 0;
    e.sigma_high = kInf;
  }
  return e;
}

HorizonEstimates estimate_over_horizons(const std::vector<ThresholdTrial>& trials,
                                        const FitOptions& options) {
  HorizonEstimates h;
  for (const ThresholdTrial& t : trials) h.T_max = std::max(h.T_max, t.length);
  if (h.T_max <= 0) return h;
  for (double div : {8.0, 4.0, 2.0, 1.0}) {
    ThresholdEstimate e = estimate_threshold(trials, h.T_max / div, options);
    if (div == 1.0 || (e.seeds >= 2 && e.has_estimate)) h.at.push_back(std::move(e));
  }
  // The longest T with a 95 % interval, else the longest with an estimate, else T_max.
  h.headline = h.at.size() - 1;
  const auto longest = [&](auto&& good) {
    for (std::size_t k = h.at.size(); k-- > 0;)
      if (good(h.at[k])) return std::optional<std::size_t>(k);
    return std::optional<std::size_t>();
  };
  if (const auto k = longest([](const ThresholdEstimate& e) { return e.statistical; })) {
    h.headline = *k;
  } else if (const auto k2 = longest([](const ThresholdEstimate& e) { return e.has_estimate; })) {
    h.headline = *k2;
  }
  const ThresholdEstimate& last = h.at[h.headline];
  const ThresholdEstimate* half = nullptr;
  for (const ThresholdEstimate& e : h.at) {
    if (e.horizon == last.horizon / 2) half = &e;
  }
  if (last.has_estimate && half && half->has_estimate) {
    const double moved = last.Fs - half->Fs;
    const double half_width = 0.5 * (last.Fs_high - last.Fs_low);
    if (std::fabs(moved) > half_width) {
      h.converged = false;
      h.convergence_note = fmt::format(
          "not converged in T: F_s moved by {:+.3g} ({:+.1f} %) from T = {:g} to {:g} tau, more "
          "than its half-interval {:.3g}",
          moved, 100 * moved / last.Fs, last.horizon / 2, last.horizon, half_width);
    }
  }
  return h;
}

}  // namespace wetsweep
