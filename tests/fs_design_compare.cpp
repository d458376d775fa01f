// F_s to a 2 % interval: the sequential design (Neyer's D-optimal test, plans/design_step.h)
// against per-seed bisection, on synthetic studies through the real planners and the real
// estimator (studies/fs_estimate/coverage.sh runs it; the table is in studies/fs_estimate/NOTES.md). The fake worker of
// synthetic_thresholds.h answers the trials: F_s = 1, the spread sigma and within-seed noise w
// given, arrest times t_a = tau F / (theta - F) with tau = 20 against trials of T = 1000 tau (so
// a packing close to its threshold arrests after T, and the estimand is F_s(T) = F_s T / (tau +
// T)). Worker-tau counts each trial to its arrest plus the 200-tau window, or its whole length,
// and each packing's preparation once (50 tau, as measured at L = 18). Bisection over [0.6, 1.6]
// (tolerance 0.01, half the target: a coarser bracket is shared by every seed when sigma is small and leaves the spread unresolved) adds seeds one at a time until the estimate's 95 % half-interval is within
// 2 %; the design runs to its own fixed N. Coverage is of F_s(T) by the 95 % interval at the stop.
//   fs_design_compare STUDIES [SIGMA W/SIGMA]...   (default: the nine cases of the table)
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "estimate/threshold_fit.h"
#include "plans/bisection_plan.h"
#include "plans/design_step.h"
#include "step_gate.h"
#include "synthetic_thresholds.h"

namespace {

using namespace wetsweep;

constexpr double kTarget = 0.02, kTolerance = 0.01, kDuration = 1000, kArrestTau = 20;
constexpr double kWindow = 200, kPreparation = 50;

struct Tally {
  int studies = 0, covered = 0, reached = 0, statistical = 0;
  double trials = 0, seeds = 0, tau = 0, half = 0;
  void add(const std::vector<ThresholdTrial>& done, const ThresholdEstimate& e, double truth) {
    ++studies;
    statistical += e.statistical;
    covered += e.statistical && e.Fs_low <= truth && truth <= e.Fs_high;
    const double h = 0.5 * (e.Fs_high - e.Fs_low) / truth;
    reached += e.statistical && h <= kTarget;
    half += e.statistical ? h : 0;
    trials += static_cast<double>(done.size());
    std::set<std::int64_t> s;
    for (const ThresholdTrial& t : done) {
      tau += trial_cost(t, kWindow);
      s.insert(t.seed);
    }
    tau += kPreparation * static_cast<double>(s.size());
    seeds += static_cast<double>(s.size());
  }
  double mean_tau() const { return tau / studies; }
  double mean_half() const { return half / std::max(1, statistical); }
  std::string row() const {
    return fmt::format("{:6.1f} | {:5.1f} | {:7.0f} | {:5.1f} % | {:4.2f} % | {:5.1f} %",
                       trials / studies, seeds / studies, tau / studies,
                       100.0 * covered / studies, 100 * half / std::max(1, statistical),
                       100.0 * reached / studies);
  }
};

std::vector<ThresholdTrial> bisection_to_target(const synthetic::Law& law, std::uint64_t study,
                                                ThresholdEstimate& e) {
  FitOptions fast;
  fast.sigma_interval = false;
  std::vector<ThresholdTrial> all;
  for (int seed = 1; seed <= 400; ++seed) {
    std::vector<double> arrested, fluid;
    std::vector<double> next = first_trials(0.6, 1.6, kTolerance, 1);
    for (int round = 0; round < 20 && !next.empty(); ++round) {
      for (double F : next) {
        const ThresholdTrial t = synthetic::run_trial(law, study, seed, F, kDuration);
        all.push_back(t);
        (t.arrested ? arrested : fluid).push_back(F);
      }
      const BisectionStep s = next_trials(arrested, fluid, kTolerance, 1);
      if (s.closed) break;
      next = s.next;
    }
    if (seed >= 3 && step_model_near_target(all, kDuration, kTarget)) {
      e = estimate_threshold(all, kDuration, fast);
      if (e.statistical && 0.5 * (e.Fs_high - e.Fs_low) <= kTarget * e.Fs) break;
    }
  }
  return all;
}

std::vector<ThresholdTrial> design_to_stop(const synthetic::Law& law, std::uint64_t study,
                                           ThresholdEstimate& e) {
  DesignSettings s;
  s.low = 0.6;
  s.high = 1.6;
  s.target = kTarget;
  s.max_seeds = 400;
  s.duration = kDuration;
  s.arrested_time = kWindow;
  s.preparation_tau = kPreparation;
  std::vector<ThresholdTrial> done;
  for (int round = 0; round < 1000; ++round) {
    const DesignStep step = next_design_trials(done, {}, s, 2);
    if (step.finished || step.next.empty()) break;
    for (const PlannedTrial& p : step.next) {
      done.push_back(synthetic::run_trial(law, study, p.seed, p.F, kDuration));
    }
  }
  FitOptions fast;
  fast.sigma_interval = false;
  e = estimate_threshold(done, kDuration, fast);
  return done;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc % 2 != 0) {
    std::fprintf(stderr, "usage: fs_design_compare STUDIES [SIGMA W/SIGMA]...\n");
    return 2;
  }
  const int n = std::atoi(argv[1]);
  std::vector<std::pair<double, double>> cases;
  for (int k = 2; k + 1 < argc; k += 2) cases.emplace_back(std::atof(argv[k]), std::atof(argv[k + 1]));
  if (cases.empty()) {
    for (double sigma : {0.01, 0.03, 0.06})
      for (double w : {0.0, 0.5, 2.0}) cases.emplace_back(sigma, w);
  }
  if (n < 1) {
    std::fprintf(stderr, "fs_design_compare: STUDIES >= 1\n");
    return 2;
  }
  std::printf(
      "%d studies per case; F_s(T) = %.5f; trials | packings | worker-tau | coverage | mean "
      "half-width | reached 2 %%\n",
      n, synthetic::Law{1.0, 0, kArrestTau, 0}.Fs_at(kDuration));
  std::printf(
      "| sigma | w | design: trials | packings | worker-tau | coverage | half-width | "
      "reached | bisection: trials | seeds | worker-tau | coverage | half-width | reached | "
      "worker-tau ratio | at equal width |\n");
  for (const auto& [sigma, w_ratio] : cases) {
    const synthetic::Law law{1.0, sigma, kArrestTau, w_ratio * sigma};
    const double truth = law.Fs_at(kDuration);
    Tally design, bisection;
    for (int k = 0; k < n; ++k) {
      const std::uint64_t study = 4242 + static_cast<std::uint64_t>(k);
      ThresholdEstimate e;
      const auto d = design_to_stop(law, study, e);
      design.add(d, e, truth);
      const auto b = bisection_to_target(law, study, e);
      bisection.add(b, e, truth);
    }
    // Worker-tau scales as the inverse square of the half-width: at equal width the ratio is
    // the raw one times (bisection's half-width / the design's)^2.
    const double raw = bisection.mean_tau() / design.mean_tau();
    const double widths = bisection.mean_half() / design.mean_half();
    std::printf("| %.2f | %.1f sigma | %s | %s | %.2f | %.2f |\n", sigma, w_ratio,
                design.row().c_str(), bisection.row().c_str(), raw, raw * widths * widths);
    std::fflush(stdout);
  }
  return 0;
}
