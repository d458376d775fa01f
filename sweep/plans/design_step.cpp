#include "plans/design_step.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "estimate/threshold_fit.h"
#include "estimate/threshold_likelihood.h"
#include "estimate/probit_information.h"
#include "estimate/reference_posterior.h"
#include "plans/d_optimal.h"

namespace wetsweep {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// One D-optimal trial's information on mu, in units of 1 / s^2: probit_weight(1.138).
constexpr double kDOptimalWeight = 0.3909;
// The posterior grid: mu x log s, and the share of its mass the design keeps.
constexpr int kMuNodes = 33, kSNodes = 21;
constexpr double kKeptMass = 0.999;

double on_grid(double F, double grid) { return std::round(F / grid) * grid; }

// What a set of verdicts says at the design's horizon.
struct Verdicts {
  double top_arrested = -kInf, bottom_fluid = kInf;
  int arrested = 0, fluid = 0;
  bool both() const { return arrested > 0 && fluid > 0; }
  bool overlap() const { return top_arrested > bottom_fluid; }  // a tie is no overlap
  void add(const ThresholdTrial& t, double horizon) {
    const Outcome o = outcome_at(t, horizon);
    if (o == Outcome::kArrested) ++arrested, top_arrested = std::max(top_arrested, t.F);
    if (o == Outcome::kFluid) ++fluid, bottom_fluid = std::min(bottom_fluid, t.F);
  }
};

// The done trials in the order they were planned (seeds are drawn in order), cut where a seed
// below is still running: what the fixed rule reads is the same whatever finished first.
std::vector<ThresholdTrial> settled_prefix(const std::vector<ThresholdTrial>& done,
                                           const std::vector<PlannedTrial>& running) {
  std::vector<ThresholdTrial> sorted = done;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const ThresholdTrial& a, const ThresholdTrial& b) { return a.seed < b.seed; });
  std::int64_t first_running = std::numeric_limits<std::int64_t>::max();
  for (const PlannedTrial& p : running) first_running = std::min(first_running, p.seed);
  std::size_t n = 0;
  while (n < sorted.size() && sorted[n].seed < first_running) ++n;
  sorted.resize(n);
  return sorted;
}

// The posterior of (mu, s) given the trials, under a flat prior in mu over the forces tried
// (widened by a quarter of their span) and in log s from two grid steps to their span: the
// threshold likelihood (threshold_likelihood.h, whose sigma is s for one trial per packing) on a
// kMuNodes x kSNodes grid, pruned to the nodes holding kKeptMass of it.
struct Posterior {
  std::vector<PosteriorPoint> points;
  double mean_mu = 0, rms_s = 0;
  double median_s = 0;
};
Posterior posterior(const std::vector<ThresholdTrial>& trials, double horizon, double grid) {
  Posterior post;
  const std::vector<SeedData> seeds = seed_data(trials, horizon);
  double lowest = kInf, highest = -kInf;
  for (const ThresholdTrial& t : trials) lowest = std::min(lowest, t.F), highest = std::max(highest, t.F);
  const double span = std::max(highest - lowest, 4 * grid);
  const double mu_lo = lowest - 0.25 * span, mu_hi = highest + 0.25 * span;
  const double ls_lo = std::log(2 * grid), ls_hi = std::log(span);
  std::vector<PosteriorPoint> all;
  double top = -kInf;
  for (int i = 0; i < kMuNodes; ++i) {
    for (int j = 0; j < kSNodes; ++j) {
      const double mu = mu_lo + (mu_hi - mu_lo) * i / (kMuNodes - 1);
      const double s = std::exp(ls_lo + (ls_hi - ls_lo) * j / (kSNodes - 1));
      const double ll = log_likelihood(seeds, mu, s);
      all.push_back({mu, s, ll});
      top = std::max(top, ll);
    }
  }
  double total = 0;
  for (PosteriorPoint& p : all) total += p.weight = std::exp(p.weight - top);
  std::sort(all.begin(), all.end(),
            [](const PosteriorPoint& a, const PosteriorPoint& b) { return a.weight > b.weight; });
  double kept = 0;
  for (const PosteriorPoint& p : all) {
    if (kept >= kKeptMass * total) break;
    kept += p.weight;
    post.points.push_back(p);
  }
  double s2 = 0;
  for (PosteriorPoint& p : post.points) {
    p.weight /= kept;
    post.mean_mu += p.weight * p.mu;
    s2 += p.weight * p.s * p.s;
  }
  post.rms_s = std::sqrt(s2);
  std::vector<PosteriorPoint> by_s = post.points;
  std::sort(by_s.begin(), by_s.end(),
            [](const PosteriorPoint& a, const PosteriorPoint& b) { return a.s < b.s; });
  double below = 0;
  for (const PosteriorPoint& p : by_s) {
    below += p.weight;
    post.median_s = p.s;
    if (below >= 0.5) break;
  }
  return post;
}

// N from the first settled trials after the overlap: the fewest trials for which D-optimal
// trials more (each worth kDOptimalWeight / s^2 of information on mu and a quarter of an exact
// threshold on s) bring the information on mu, at the posterior's mean mu and median s, to
// cutoff / (target mu)^2, the cutoff being the estimate's own for single-trial data
// (threshold_fit.h) at the level its interval is read at (reference_posterior.h). 0 without a
// target.
int fixed_trials(const std::vector<ThresholdTrial>& prefix, const DesignSettings& s,
                 double grid) {
  if (!(s.target > 0)) return 0;
  const Posterior post = posterior(prefix, s.duration, grid);
  std::vector<double> forces;
  for (const ThresholdTrial& t : prefix) forces.push_back(t.F);
  const double sd = post.median_s, half = s.target * post.mean_mu;
  const double have = 1 / probit_information(forces, post.mean_mu, sd).mu_variance();
  const double worth = single_trial_seeds(prefix, s.duration, post.mean_mu, sd);
  constexpr double kSWorth = 0.253;  // probit_weight(1.138) 1.138^2 / 2
  const int n = static_cast<int>(prefix.size());
  for (int more = 0;; ++more) {
    const double cutoff = kSingleTrialCutoffScale * likelihood_cutoff(worth + kSWorth * more);
    if (n + more >= s.max_seeds ||
        (std::isfinite(cutoff) &&
         have + more * kDOptimalWeight / (sd * sd) >= cutoff / (half * half))) {
      return n + more;
    }
  }
}

std::string estimate_text(const ThresholdEstimate& e) {
  return e.has_estimate ? fmt::format("{:.6g} [{:.6g}, {:.6g}]", e.Fs, e.Fs_low, e.Fs_high)
                        : e.note;
}

}  // namespace

double design_grid(const DesignSettings& s) {
  const double resolution = s.target > 0 ? s.target : 0.01;
  return resolution * 0.5 * (s.low + s.high) / 20;
}

double trial_cost(const ThresholdTrial& t, double arrested_time) {
  return t.arrested ? std::min(t.length, t.arrest_time + arrested_time) : t.length;
}

DesignStep next_design_trials(const std::vector<ThresholdTrial>& done,
                              const std::vector<PlannedTrial>& running, const DesignSettings& s,
                              int free_slots) {
  DesignStep step;
  // Rounds are planned whole, once the last one is done: every decision then reads the same
  // trials whatever the order in which they finished, so a run, a resumed run and a run with
  // other timings plan the same trials. (Planning each free worker from whatever had finished
  // made two real runs of one L = 18 design on the same packings take 27, 33 and 39 trials; a
  // lag rule that kept every worker busy instead lost a third of the design's information at
  // sigma = 1 %, studies/fs_estimate/NOTES.md.) The cost is wall time, never worker-tau.
  if (!running.empty()) return step;
  std::set<std::int64_t> seeds_done, seeds_used;
  for (const ThresholdTrial& t : done) {
    step.spent_tau += trial_cost(t, s.arrested_time);
    seeds_done.insert(t.seed);
    seeds_used.insert(t.seed);
  }
  for (const PlannedTrial& p : running) seeds_used.insert(p.seed);
  step.spent_tau += s.preparation_tau * static_cast<double>(seeds_done.size());
  const double grid = design_grid(s);
  const double sigma_g = s.sigma_guess > 0 ? s.sigma_guess : (s.high - s.low) / 6;

  // Where the trials stand: the part, and N once fixed (fix_after settled trials after the
  // first that made both verdicts).
  const std::vector<ThresholdTrial> ordered = settled_prefix(done, running);
  Verdicts all, replay;
  for (const ThresholdTrial& t : done) all.add(t, s.duration);
  step.part = all.both() ? 2 : 1;
  for (std::size_t k = 0; k < ordered.size(); ++k) {
    replay.add(ordered[k], s.duration);
    if (replay.overlap()) {
      const std::size_t at = k + 1 + static_cast<std::size_t>(s.fix_after);
      if (at <= ordered.size()) {
        const int n = fixed_trials({ordered.begin(), ordered.begin() + at}, s, grid);
        if (n > 0) step.fixed_trials = std::max(s.min_seeds, n);  // 0: no target, no N
      }
      break;
    }
  }
  FitOptions final_fit;
  final_fit.sigma_interval = false;
  // At N the design stops once the trials give F_s an interval; where they do not yet (the fit
  // puts s so small that the verdicts say too little of it) it goes on, a round at a time, as
  // Neyer's test goes on until the verdicts overlap.
  const bool at_N = step.fixed_trials > 0 && static_cast<int>(done.size()) >= step.fixed_trials;
  if (at_N) step.estimate = estimate_threshold(done, s.duration, final_fit);
  const bool past_N = at_N && !step.estimate.statistical;
  if (at_N && !past_N) {
    step.finished = running.empty();
    step.why = fmt::format(
        "N = {} trials done (fixed {} trials after the first overlap): F_s = {} from {} "
        "packings, {:.0f} worker-tau",
        step.fixed_trials, s.fix_after, estimate_text(step.estimate), seeds_done.size(),
        step.spent_tau);
    return step;
  }
  const double running_cost = (0.5 * (s.duration + s.arrested_time) + s.preparation_tau) *
                              static_cast<double>(running.size());
  if (s.budget_tau > 0 && step.spent_tau + running_cost >= s.budget_tau) {
    step.estimate = estimate_threshold(done, s.duration, final_fit);
    step.finished = running.empty();
    step.why = fmt::format("budget of {:g} worker-tau spent ({:.0f} done{}); F_s = {}",
                           s.budget_tau, step.spent_tau,
                           running.empty() ? "" : fmt::format(", {} running", running.size()),
                           estimate_text(step.estimate));
    return step;
  }
  std::int64_t next_seed = seeds_used.empty() ? s.first_seed : *seeds_used.rbegin() + 1;
  const std::int64_t last_seed = s.first_seed + s.max_seeds - 1;
  int slots = std::min<int>(free_slots, static_cast<int>(last_seed - next_seed + 1));
  if (step.fixed_trials > 0 && !past_N) {
    slots = std::min<int>(slots, step.fixed_trials - static_cast<int>(done.size() + running.size()));
  }
  if (slots <= 0) {
    if (next_seed > last_seed && running.empty()) {
      step.estimate = estimate_threshold(done, s.duration, final_fit);
      step.finished = true;
      step.why = fmt::format("the pool of {} seeds is used up; F_s = {}", s.max_seeds,
                             estimate_text(step.estimate));
    }
    return step;
  }
  if (done.empty() && !running.empty()) return step;  // the first round is still out

  std::vector<double> levels;  // every force tried or being tried: its information counts
  for (const ThresholdTrial& t : done) levels.push_back(t.F);
  for (const PlannedTrial& p : running) levels.push_back(p.F);
  auto plan = [&](double F) {
    F = std::max(grid, on_grid(F, grid));  // a force amplitude stays positive
    step.next.push_back({next_seed++, F});
    levels.push_back(F);
  };

  if (levels.empty()) {  // part I, the first round: spread over [low, high]
    for (int j = 0; j < slots; ++j) plan(s.low + (s.high - s.low) * (j + 0.5) / slots);
    step.why = fmt::format("part I: {} packings across [{:.6g}, {:.6g}]", slots, s.low, s.high);
    return step;
  }
  if (step.part == 1) {  // every verdict the same: step outward by 1.5 sigma_g
    const bool up = all.fluid == 0;  // only arrests: F_s lies above
    double edge = up ? *std::max_element(levels.begin(), levels.end())
                     : *std::min_element(levels.begin(), levels.end());
    for (int j = 0; j < slots; ++j) {
      edge = up ? edge + 1.5 * sigma_g
                : (edge - 1.5 * sigma_g > grid ? edge - 1.5 * sigma_g : 0.5 * edge);
      plan(edge);
    }
    step.why = fmt::format("part I: every verdict {} so far; stepping {} by 1.5 sigma_g = {:.3g}",
                           up ? "arrested" : "fluid", up ? "up" : "down", 1.5 * sigma_g);
    return step;
  }
  // Part II: Bayesian D-optimal picks, each counting those before it.
  const Posterior post = posterior(done, s.duration, grid);
  const double step_F = grid * std::max(1.0, std::round(0.1 * post.rms_s / grid));
  const double lo = std::max(grid, post.mean_mu - 3 * post.rms_s), hi = post.mean_mu + 3 * post.rms_s;
  // Expected worker-tau of an arrested trial: the median arrest seen plus the window (a
  // quarter of the duration before any arrest), its preparation added; a fluid one runs it all.
  std::vector<double> arrests;
  for (const ThresholdTrial& t : done)
    if (outcome_at(t, s.duration) == Outcome::kArrested) arrests.push_back(t.arrest_time);
  std::sort(arrests.begin(), arrests.end());
  const double arrested_cost =
      std::min(s.duration, (arrests.empty() ? 0.25 * s.duration : arrests[arrests.size() / 2]) +
                               s.arrested_time) +
      s.preparation_tau;
  const double fluid_cost = s.duration + s.preparation_tau;
  for (int j = 0; j < slots; ++j) {
    plan(bayesian_d_optimal_force(post.points, levels, lo, hi, step_F, arrested_cost, fluid_cost));
  }
  step.why = fmt::format(
      "part II: Bayesian D-optimal (posterior mu {:.6g}, rms s {:.3g}, {} nodes); {}",
      post.mean_mu, post.rms_s, post.points.size(),
      past_N ? fmt::format("past N = {}: {}", step.fixed_trials, step.estimate.note)
      : step.fixed_trials > 0 ? fmt::format("N = {} fixed", step.fixed_trials)
                            : fmt::format("N fixed {} trials into part II", s.fix_after));
  return step;
}

}  // namespace wetsweep
