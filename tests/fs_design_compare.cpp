// Trials to a 2 % interval, the sequential design against per-seed bisection, with the coverage
// each reaches when it stops there (studies/fs_estimate/coverage.sh runs it). The fake worker of
// synthetic_thresholds.h answers the trials (F_s = 1, sigma given); bisection over [0.6, 1.6] adds
// seeds one at a time until the threshold estimate's 95 % half-interval is within 2 %; the design
// runs until its own stopping rule says the same.
//   fs_design_compare SIGMA STUDIES [MAX_SEEDS]
#include <cstdio>
#include <cstdlib>
#include <set>

#include "estimate/threshold_fit.h"
#include "plans/bisection_plan.h"
#include "plans/design_step.h"
#include "synthetic_thresholds.h"

namespace {

using namespace wetsweep;

constexpr double kTarget = 0.02, kTolerance = 0.04, kDuration = 1000;

bool within_target(const ThresholdEstimate& e) {
  return e.method == "profile likelihood" && 0.5 * (e.Fs_high - e.Fs_low) <= kTarget * e.Fs;
}

struct Tally {
  int studies = 0, covered = 0, reached = 0;
  double trials = 0, seeds = 0, tau = 0;
  void add(const std::vector<ThresholdTrial>& trials_done, const ThresholdEstimate& e, bool hit) {
    ++studies;
    covered += e.has_estimate && e.Fs_low <= 1 && 1 <= e.Fs_high;
    reached += hit;
    trials += trials_done.size();
    for (const ThresholdTrial& t : trials_done) tau += trial_cost(t, 200);
    std::set<std::int64_t> s;
    for (const ThresholdTrial& t : trials_done) s.insert(t.seed);
    seeds += s.size();
  }
  void print(const char* what, double sigma) const {
    std::printf(
        "to +-2 %%  %-9s sigma %.3f F_s: target reached in %d/%d, coverage %5.1f %%, mean trials "
        "%6.1f, mean seeds %5.1f, mean worker-tau %7.0f\n",
        what, sigma, reached, studies, 100.0 * covered / studies, trials / studies, seeds / studies,
        tau / studies);
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: fs_design_compare SIGMA STUDIES [MAX_SEEDS]\n");
    return 2;
  }
  const double sigma = std::atof(argv[1]);
  const int n = std::atoi(argv[2]);
  const int max_seeds = argc > 3 ? std::atoi(argv[3]) : 200;
  if (!(sigma > 0) || n < 1 || max_seeds < 3) {
    std::fprintf(stderr, "fs_design_compare: SIGMA > 0, STUDIES >= 1, MAX_SEEDS >= 3\n");
    return 2;
  }
  const synthetic::Law law{1.0, sigma, 0};
  FitOptions fast;
  fast.sigma_interval = false;
  Tally bisection, design;
  for (int k = 0; k < n; ++k) {
    const std::uint64_t study = 4242 + k;
    std::vector<ThresholdTrial> all;
    ThresholdEstimate e;
    bool hit = false;
    for (int seed = 1; seed <= max_seeds && !hit; ++seed) {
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
      if (seed >= 3) {
        e = estimate_threshold(all, kDuration, fast);
        hit = within_target(e);
      }
    }
    bisection.add(all, e, hit);

    DesignSettings s;
    s.low = 0.6;
    s.high = 1.6;
    s.target = kTarget;
    s.max_seeds = max_seeds;
    s.duration = kDuration;
    std::vector<ThresholdTrial> done;
    DesignStep step;
    for (int round = 0; round < 1000; ++round) {
      step = next_design_trials(done, {}, s, 2);
      if (step.finished || step.next.empty()) break;
      for (const PlannedTrial& p : step.next) {
        done.push_back(synthetic::run_trial(law, study, p.seed, p.F, kDuration));
      }
    }
    design.add(done, estimate_threshold(done, kDuration, fast), step.finished);
  }
  bisection.print("bisection", sigma);
  design.print("design", sigma);
  return 0;
}
