#include "plans/design_step.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "estimate/threshold_likelihood.h"

namespace wetsweep {
namespace {

double on_grid(double F, double grid) { return std::round(F / grid) * grid; }

// The model's (mu, sigma) for choosing trials: the likelihood fit where there is one (sigma no
// smaller than a quarter of F_s's interval), else the pooled gap between arrested and fluid
// verdicts, else a widening.
struct DesignModel {
  double mu = 0, sigma = 0;
  std::string basis;
};

DesignModel design_model(const ThresholdEstimate& e, const std::vector<ThresholdTrial>& done,
                         double grid) {
  DesignModel m;
  double top_arrested = -1, bottom_fluid = -1, lowest = -1, highest = -1;
  for (const ThresholdTrial& t : done) {
    const bool a = outcome_at(t, e.horizon) == Outcome::kArrested;
    if (a) top_arrested = std::max(top_arrested, t.F);
    if (!a) bottom_fluid = bottom_fluid < 0 ? t.F : std::min(bottom_fluid, t.F);
    lowest = lowest < 0 ? t.F : std::min(lowest, t.F);
    highest = std::max(highest, t.F);
  }
  if (e.method == "profile likelihood") {
    m.mu = e.Fs;
    m.sigma = std::max(e.has_sigma ? e.sigma : 0.0, 0.25 * (e.Fs_high - e.Fs_low));
    m.basis = e.method;
  } else if (top_arrested > 0 && bottom_fluid > 0) {
    // Separated (or too few seeds): probe around the pooled gap, with a spread of at least
    // 2 % of it, so that the new seeds' trials can overlap and resolve the spread.
    m.mu = 0.5 * (top_arrested + bottom_fluid);
    m.sigma = std::max(0.5 * std::fabs(bottom_fluid - top_arrested), 0.02 * m.mu);
    m.basis = "the gap between arrested and fluid verdicts";
  } else if (bottom_fluid < 0) {  // every trial arrested: F_s lies above
    m.mu = 1.5 * highest;
    m.sigma = 0.25 * m.mu;
    m.basis = "widening upward (every trial arrested)";
  } else {  // every trial flowed: F_s lies below
    m.mu = lowest / 1.5;
    m.sigma = 0.25 * m.mu;
    m.basis = "widening downward (every trial flowed)";
  }
  m.sigma = std::max(m.sigma, grid);
  return m;
}

struct Candidate {
  PlannedTrial trial;
  double gain = 0, cost = 1;
  bool new_seed = false;
  double score() const { return gain / cost; }
};

}  // namespace

double design_grid(const DesignSettings& s) {
  const double resolution = s.target > 0 ? s.target : 0.01;  // target 0: until the budget
  return resolution * 0.5 * (s.low + s.high) / 4;
}

double trial_cost(const ThresholdTrial& t, double arrested_time) {
  return t.arrested ? std::min(t.length, t.arrest_time + arrested_time) : t.length;
}

DesignStep next_design_trials(const std::vector<ThresholdTrial>& done,
                              const std::vector<PlannedTrial>& running, const DesignSettings& s,
                              int free_slots) {
  DesignStep step;
  for (const ThresholdTrial& t : done) step.spent_tau += trial_cost(t, s.arrested_time);
  FitOptions fast;
  fast.sigma_interval = false;
  step.estimate = estimate_threshold(done, s.duration, fast);
  const ThresholdEstimate& e = step.estimate;

  std::set<std::int64_t> seeds, busy;
  for (const ThresholdTrial& t : done) seeds.insert(t.seed);
  for (const PlannedTrial& p : running) seeds.insert(p.seed), busy.insert(p.seed);
  const int seeds_done = static_cast<int>(seed_data(done, s.duration).size());

  // Expected worker-tau of a trial: its arrest (the median seen so far) plus the window, or the
  // whole duration.
  std::vector<double> arrests;
  for (const ThresholdTrial& t : done)
    if (t.arrested) arrests.push_back(t.arrest_time);
  std::sort(arrests.begin(), arrests.end());
  const double cost_arrested =
      std::min(s.duration, (arrests.empty() ? 0.25 * s.duration : arrests[arrests.size() / 2]) +
                               s.arrested_time);
  const double cost_fluid = s.duration;
  const double running_cost = 0.5 * (cost_arrested + cost_fluid) * running.size();

  const bool reached = e.method == "profile likelihood" && seeds_done >= s.min_seeds &&
                       0.5 * (e.Fs_high - e.Fs_low) <= s.target * e.Fs;
  if (reached) {
    step.finished = running.empty();
    step.why = fmt::format(
        "target reached: F_s = {:.6g} [{:.6g}, {:.6g}] (+-{:.2f} %) from {} "
        "seeds, {} trials, {:.0f} worker-tau",
        e.Fs, e.Fs_low, e.Fs_high, 50 * (e.Fs_high - e.Fs_low) / e.Fs, seeds_done, e.trials,
        step.spent_tau);
    return step;
  }
  if (s.budget_tau > 0 && step.spent_tau + running_cost >= s.budget_tau) {
    step.finished = running.empty();
    step.why = fmt::format(
        "budget of {:g} worker-tau spent ({:.0f} done{}); F_s = {}", s.budget_tau, step.spent_tau,
        running.empty() ? "" : fmt::format(", {} running", running.size()),
        e.has_estimate ? fmt::format("{:.6g} [{:.6g}, {:.6g}]", e.Fs, e.Fs_low, e.Fs_high)
                       : e.note);
    return step;
  }
  if (free_slots <= 0) return step;
  const double grid = design_grid(s);

  if (done.empty() && running.empty()) {  // the first round: seeds across [low, high]
    const int m = std::clamp(std::max(s.min_seeds, free_slots), 1, s.max_seeds);
    for (int k = 0; k < m; ++k) {
      const double F = m == 1 ? 0.5 * (s.low + s.high) : s.low + (s.high - s.low) * k / (m - 1);
      step.next.push_back({s.first_seed + k, on_grid(F, grid)});
    }
    step.why = fmt::format("first round: {} new seeds across [{:.6g}, {:.6g}]", m, s.low, s.high);
    return step;
  }

  const DesignModel model = design_model(e, done, grid);
  const double sig2 = model.sigma * model.sigma;
  std::map<std::int64_t, std::vector<ThresholdTrial>> trials_of;
  for (const ThresholdTrial& t : done) trials_of[t.seed].push_back(t);
  auto expected = [&](std::vector<ThresholdTrial> base, double F, double* p_arrest) {
    // E Var(theta | base + a trial at F), and the trial's arrest probability.
    const std::int64_t seed = base.empty() ? -1 : base.front().seed;
    ThresholdTrial a{seed, F, s.duration, true, 0}, f{seed, F, s.duration, false, -1};
    std::vector<ThresholdTrial> with_a = base, with_f = base;
    with_a.push_back(a);
    with_f.push_back(f);
    const SeedData da = seed_data(with_a, s.duration).front();
    const SeedData df = seed_data(with_f, s.duration).front();
    double p = 0;
    if (base.empty()) {
      const double z = (model.mu - F) / model.sigma;
      p = (1 - kLapse) * normal_cdf(z) + kLapse * normal_cdf(-z);
    } else {
      p = arrest_probability(seed_data(base, s.duration).front(), F, model.mu, model.sigma);
    }
    *p_arrest = p;
    return p * conditional_theta(da, model.mu, model.sigma).variance +
           (1 - p) * conditional_theta(df, model.mu, model.sigma).variance;
  };
  auto cost_of = [&](double p) { return p * cost_arrested + (1 - p) * cost_fluid; };

  std::set<std::int64_t> picked;
  int new_seeds = 0;
  std::int64_t next_seed = seeds.empty() ? s.first_seed : *seeds.rbegin() + 1;
  int n_existing = 0;
  for (int k = 0; k < free_slots; ++k) {
    std::vector<Candidate> cands;
    for (const auto& [seed, ts] : trials_of) {
      if (busy.count(seed) || picked.count(seed)) continue;
      const auto data = seed_data(ts, s.duration);
      if (data.empty()) continue;
      const Moments m = conditional_theta(data.front(), model.mu, model.sigma);
      const double F = on_grid(m.mean, grid);
      bool tried = false;
      for (const ThresholdTrial& t : ts) tried |= std::fabs(t.F - F) < 0.5 * grid;
      if (tried || F <= 0) continue;
      double p = 0;
      const double ev = expected(ts, F, &p);
      cands.push_back({{seed, F}, m.variance - ev, cost_of(p), false});
    }
    if (static_cast<int>(seeds.size()) + new_seeds < s.max_seeds) {
      for (double F : {model.mu - model.sigma, model.mu, model.mu + model.sigma}) {
        const double Fg = on_grid(F, grid);
        if (Fg <= 0) continue;
        double p = 0;
        const double ev = expected({}, Fg, &p);
        cands.push_back({{next_seed, Fg}, sig2 - ev, cost_of(p), true});
      }
    }
    if (cands.empty()) break;
    const Candidate best = *std::max_element(
        cands.begin(), cands.end(),
        [](const Candidate& a, const Candidate& b) { return a.score() < b.score(); });
    if (best.gain <= 0) break;
    step.next.push_back(best.trial);
    if (best.new_seed) {
      ++new_seeds;
      ++next_seed;
    } else {
      picked.insert(best.trial.seed);
      ++n_existing;
    }
  }
  step.why = fmt::format(
      "{} new seed(s), {} trial(s) of existing seeds (model: mu {:.6g}, sigma {:.3g} from {}); "
      "F_s so far {}",
      new_seeds, n_existing, model.mu, model.sigma, model.basis,
      e.has_estimate ? fmt::format("{:.6g} [{:.6g}, {:.6g}]", e.Fs, e.Fs_low, e.Fs_high) : e.note);
  return step;
}

}  // namespace wetsweep
