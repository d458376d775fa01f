#include "bisection_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "registration.h"
#include "spec_oracle.h"

namespace wetsweep {
namespace {

using nlohmann::json;
using wetstore::BisectionChain;
using wetstore::BisectionTrial;
using wetstore::RunState;

double on_grid(double x, double tolerance) {
  const double g = tolerance / 16;
  return std::round(x / g) * g;
}

std::vector<double> cuts(double lo, double hi, int k, double tolerance) {
  std::vector<double> out;
  for (int j = 1; j <= k; ++j) {
    out.push_back(on_grid(lo + (hi - lo) * j / (k + 1), tolerance));
  }
  return out;
}

class BisectionPlan final : public AdaptivePlan {
 public:
  explicit BisectionPlan(const PlanContext& ctx) : ctx_(ctx) {
    templates_ = plan_runs(ctx_.study, ctx_.wetsim);
  }

  void advance() override {
    const auto stored = ctx_.store.chains(ctx_.study_id);
    const int chosen = ctx_.study.bisection->trials_per_round;
    const int width =
        chosen > 0 ? chosen : std::clamp(ctx_.jobs / std::max<int>(1, templates_.size()), 1, 4);
    for (const PlannedRun& t : templates_) {
      const BisectionSettings& b = *t.bisection;  // the study's, with this point's axes
      const std::string key = fmt::format("{}/{}/{}", t.run_id, b.high, b.tolerance);
      auto it = std::find_if(stored.begin(), stored.end(),
                             [&](const BisectionChain& c) { return c.chain == key; });
      BisectionChain c;
      if (it != stored.end()) {
        c = *it;
      } else {
        c.chain = key;
        c.point_json = t.point.dump();
        c.seed = t.canonical["preparation"]["seed"].get<std::int64_t>();
        c.phi = t.phi;
        c.epsilon = t.epsilon;
        c.L = t.L;
        c.trials_per_round = width;
        c.tolerance = b.tolerance;
        c.low = b.low;
        c.high = b.high;
        ctx_.store.upsert_chain(ctx_.study_id, c);
      }
      step_chain(t, c);
    }
  }

 private:
  void step_chain(const PlannedRun& t, BisectionChain c) {
    const BisectionSettings& b = *t.bisection;  // this point's settings
    const std::vector<BisectionTrial> trials = ctx_.store.trials(ctx_.study_id, c.chain);
    for (const BisectionTrial& tr : trials) {
      ctx_.store.link_run(ctx_.study_id, tr.run_id, c.point_json);
    }
    if (c.state != "open") return;
    std::vector<double> arrested, fluid;
    for (const BisectionTrial& tr : trials) {
      const auto run = ctx_.store.run(tr.run_id);
      if (!run) continue;
      if (run->state == RunState::kFailed) {
        c.state = "failed";
        c.note = fmt::format("trial {} at F_e = {} failed: {}", tr.run_id, tr.F_e, run->error);
        ctx_.store.upsert_chain(ctx_.study_id, c);
        say(c, c.note);
        return;
      }
      if (run->state != RunState::kDone) return;  // the round is still running
      const auto res = ctx_.store.result(tr.run_id);
      (res && res->status == "arrested" ? arrested : fluid).push_back(tr.F_e);
    }
    std::vector<double> next;
    if (trials.empty()) {
      next = {on_grid(b.low, b.tolerance), on_grid(b.high, b.tolerance)};
      for (double x : cuts(b.low, b.high, c.trials_per_round, b.tolerance)) next.push_back(x);
    } else {
      const BisectionStep s = next_trials(arrested, fluid, b.tolerance, c.trials_per_round);
      if (s.non_monotone > 0) {
        c.note = fmt::format("{} arrested trial(s) above the lowest fluid force (ignored)",
                             s.non_monotone);
      }
      if (s.closed) {
        c.state = "closed";
        c.low = s.low;
        c.high = s.high;
        ctx_.store.upsert_chain(ctx_.study_id, c);
        say(c, fmt::format("F_s in [{:.6g}, {:.6g}] after {} rounds, {} trials", c.low, c.high,
                           c.rounds, trials.size()));
        return;
      }
      if (!fluid.empty() && s.low > 0) {
        c.low = s.low;
        c.high = s.high;
      }
      next = s.next;
    }
    if (c.rounds >= b.max_rounds) {
      c.state = "failed";
      c.note = fmt::format("no bracket within tolerance {} after {} rounds ({} arrested, {} fluid)",
                           b.tolerance, c.rounds, arrested.size(), fluid.size());
      ctx_.store.upsert_chain(ctx_.study_id, c);
      say(c, c.note);
      return;
    }
    std::vector<json> specs, points;
    for (double x : next) {
      json spec = t.canonical;
      spec["forcing"]["schedule"][0]["F_e"] = x;
      specs.push_back(std::move(spec));
      points.push_back(t.point);
    }
    const std::vector<PlannedRun> runs =
        plan_specs(specs, points, ctx_.wetsim, fmt::format("study {}: bisection", ctx_.study.file));
    ctx_.store.transaction([&] {
      register_runs(ctx_.store, ctx_.study_id, runs, ctx_.root);
      for (std::size_t k = 0; k < runs.size(); ++k) {
        ctx_.store.add_trial(ctx_.study_id, c.chain, {runs[k].run_id, next[k], c.rounds});
      }
      c.rounds += 1;
      ctx_.store.upsert_chain(ctx_.study_id, c);
    });
    std::string forces;
    for (double x : next) forces += fmt::format(" {:.6g}", x);
    say(c, fmt::format("round {}: F_e ={}", c.rounds - 1, forces));
  }

  void say(const BisectionChain& c, const std::string& what) {
    AdaptivePlan::say(fmt::format("bisection {} seed {}: {}", c.point_json, c.seed, what));
  }

  PlanContext ctx_;
  std::vector<PlannedRun> templates_;
};

}  // namespace

BisectionStep next_trials(const std::vector<double>& arrested, const std::vector<double>& fluid,
                          double tolerance, int k) {
  BisectionStep s;
  double top = 0;
  for (double x : arrested) top = std::max(top, x);
  for (double x : fluid) top = std::max(top, x);
  if (fluid.empty()) {  // arrested everywhere: F_s lies above; widen upward
    s.next = {on_grid(2 * top, tolerance)};
    return s;
  }
  const double hi = *std::min_element(fluid.begin(), fluid.end());
  double lo = -1;
  for (double a : arrested) {
    if (a < hi) lo = std::max(lo, a);
    if (a > hi) ++s.non_monotone;
  }
  if (lo < 0) {  // fluid everywhere tried: widen downward
    s.next = {on_grid(hi / 2, tolerance)};
    s.high = hi;
    return s;
  }
  s.low = lo;
  s.high = hi;
  if (hi - lo <= tolerance * (1 + 1e-9)) {
    s.closed = true;
    return s;
  }
  for (double x : cuts(lo, hi, k, tolerance)) {
    if (x > lo && x < hi) s.next.push_back(x);
  }
  s.next.erase(std::unique(s.next.begin(), s.next.end()), s.next.end());
  if (s.next.empty()) s.closed = true;  // the grid cannot cut it finer
  return s;
}

std::unique_ptr<AdaptivePlan> make_bisection_plan(const PlanContext& ctx) {
  return std::make_unique<BisectionPlan>(ctx);
}

}  // namespace wetsweep
