#include "plans/design_step.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "estimate/threshold_fit.h"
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

  // At least min_seeds seeds bracketed from both sides: single-trial seeds say little of sigma,
  // and an interval read off them the first time it meets the target is too often narrow by
  // chance (studies/fs_estimate/NOTES.md: 87.5 % coverage without this rule, 92.5 % with it).
  int two_sided = 0;
  for (const SeedBracket& b : e.brackets) two_sided += b.two_sided();
  const bool reached = e.method == "profile likelihood" && two_sided >= s.min_seeds &&
                       seeds_done >= s.min_seeds && 0.5 * (e.Fs_high - e.Fs_low) <= s.target * e.Fs;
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
  // What a seed's trials tell of its theta_s, as a fraction of an exact observation:
  // f = 1 - Var(theta | trials) / sigma^2 (0: nothing beyond the population, 1: theta known).
  auto known = [&](const std::vector<ThresholdTrial>& ts) {
    const auto d = seed_data(ts, s.duration);
    if (d.empty()) return 0.0;
    return std::clamp(1 - conditional_theta(d.front(), model.mu, model.sigma).variance / sig2, 0.0,
                      1.0);
  };
  // A trial's two outcomes: the arrest probability and the seed's f after each.
  struct Outcomes {
    double p = 0, f_arrested = 0, f_fluid = 0;
    double f_expected() const { return p * f_arrested + (1 - p) * f_fluid; }
  };
  auto outcomes = [&](const std::vector<ThresholdTrial>& base, double F) {
    const std::int64_t seed = base.empty() ? -1 : base.front().seed;
    std::vector<ThresholdTrial> with_a = base, with_f = base;
    with_a.push_back({seed, F, s.duration, true, 0});
    with_f.push_back({seed, F, s.duration, false, -1});
    Outcomes o;
    if (base.empty()) {
      const double z = (model.mu - F) / model.sigma;
      o.p = (1 - kLapse) * normal_cdf(z) + kLapse * normal_cdf(-z);
    } else {
      o.p = arrest_probability(seed_data(base, s.duration).front(), F, model.mu, model.sigma);
    }
    o.f_arrested = known(with_a);
    o.f_fluid = known(with_f);
    return o;
  };
  // The half-width F_s's interval would have from seeds seen to these fractions: as the
  // Student-t interval of n = sum f exact thresholds, with sum f^2 - 1 degrees of freedom for
  // sigma (a seed half known says less of the spread than of the mean).
  auto width = [&](double sum_f, double sum_f2) {
    if (sum_f <= 1e-9) return 1e3 * model.sigma;
    const double nu = std::max(1.0, sum_f2 - 1);
    const int lo = static_cast<int>(nu);
    const double t = student_t975(lo) + (nu - lo) * (student_t975(lo + 1) - student_t975(lo));
    return t * model.sigma / std::sqrt(sum_f);
  };
  auto cost_of = [&](double p) { return p * cost_arrested + (1 - p) * cost_fluid; };

  std::map<std::int64_t, double> f_of;
  double sum_f = 0, sum_f2 = 0;
  for (const auto& [seed, ts] : trials_of) {
    f_of[seed] = known(ts);
    sum_f += f_of[seed];
    sum_f2 += f_of[seed] * f_of[seed];
  }
  std::set<std::int64_t> picked;
  int new_seeds = 0;
  std::int64_t next_seed = seeds.empty() ? s.first_seed : *seeds.rbegin() + 1;
  int n_existing = 0;
  for (int k = 0; k < free_slots; ++k) {
    const double w_now = width(sum_f, sum_f2);
    // The expected width after a trial that moves one seed's f from f0 to f_a or f_f.
    auto gain = [&](double f0, const Outcomes& o) {
      auto w = [&](double f1) { return width(sum_f - f0 + f1, sum_f2 - f0 * f0 + f1 * f1); };
      return w_now - (o.p * w(o.f_arrested) + (1 - o.p) * w(o.f_fluid));
    };
    std::vector<Candidate> cands;
    std::vector<double> f_after;
    for (const auto& [seed, ts] : trials_of) {
      if (busy.count(seed) || picked.count(seed)) continue;
      const auto data = seed_data(ts, s.duration);
      if (data.empty()) continue;
      const Moments m = conditional_theta(data.front(), model.mu, model.sigma);
      const double F = on_grid(m.mean, grid);
      bool tried = false;
      for (const ThresholdTrial& t : ts) tried |= std::fabs(t.F - F) < 0.5 * grid;
      if (tried || F <= 0) continue;
      const Outcomes o = outcomes(ts, F);
      cands.push_back({{seed, F}, gain(f_of[seed], o), cost_of(o.p), false});
      f_after.push_back(o.f_expected());
    }
    if (static_cast<int>(seeds.size()) + new_seeds < s.max_seeds) {
      for (double F : {model.mu - model.sigma, model.mu, model.mu + model.sigma}) {
        const double Fg = on_grid(F, grid);
        if (Fg <= 0) continue;
        const Outcomes o = outcomes({}, Fg);
        cands.push_back({{next_seed, Fg}, gain(0.0, o), cost_of(o.p), true});
        f_after.push_back(o.f_expected());
      }
    }
    if (cands.empty()) break;
    const std::size_t b =
        static_cast<std::size_t>(std::max_element(cands.begin(), cands.end(),
                                                  [](const Candidate& x, const Candidate& y) {
                                                    return x.score() < y.score();
                                                  }) -
                                 cands.begin());
    const Candidate& best = cands[b];
    if (best.gain <= 0) break;
    step.next.push_back(best.trial);
    // Later picks of this round see this trial's expected effect.
    const double f0 = best.new_seed ? 0.0 : f_of[best.trial.seed];
    sum_f += f_after[b] - f0;
    sum_f2 += f_after[b] * f_after[b] - f0 * f0;
    if (best.new_seed) {
      ++new_seeds;
      ++next_seed;
    } else {
      picked.insert(best.trial.seed);
      ++n_existing;
    }
  }
  if (step.next.empty() && running.empty()) {
    step.finished = true;
    step.why = fmt::format(
        "no trial adds information within the pool of {} seeds on the grid {:.3g}; F_s = {}",
        s.max_seeds, grid,
        e.has_estimate ? fmt::format("{:.6g} [{:.6g}, {:.6g}]", e.Fs, e.Fs_low, e.Fs_high)
                       : e.note);
    return step;
  }
  step.why = fmt::format(
      "{} new seed(s), {} trial(s) of existing seeds (model: mu {:.6g}, sigma {:.3g} from {}); "
      "F_s so far {}",
      new_seeds, n_existing, model.mu, model.sigma, model.basis,
      e.has_estimate ? fmt::format("{:.6g} [{:.6g}, {:.6g}]", e.Fs, e.Fs_low, e.Fs_high) : e.note);
  return step;
}

}  // namespace wetsweep
