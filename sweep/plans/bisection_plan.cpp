#include "plans/bisection_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "contract/result_document.h"
#include "study/registration.h"
#include "study/spec_oracle.h"

namespace wetsweep {
namespace {

using nlohmann::json;
using wetstore::BisectionChain;
using wetstore::BisectionTrial;
using wetstore::ChainState;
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
        c.seed = static_cast<std::int64_t>(t.seed);
        c.state_point = t.state_point;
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
    if (c.state != ChainState::kOpen) return;
    for (const BisectionTrial& tr : trials) {
      const auto run = ctx_.store.run(tr.run_id);
      if (!run) continue;
      if (run->state == RunState::kFailed) {
        return fail(c,
                    fmt::format("trial {} at F_e = {} failed: {}", tr.run_id, tr.F_e, run->error));
      }
      if (run->state != RunState::kDone) return;  // the round is still running
    }
    // Each force's verdict is that of its longest (most extended) trial.
    std::map<double, BisectionTrial> latest;
    for (const BisectionTrial& tr : trials) {
      auto it = latest.find(tr.F_e);
      if (it == latest.end() || tr.extension > it->second.extension) latest[tr.F_e] = tr;
    }
    std::vector<double> arrested, fluid;
    for (const auto& [f, tr] : latest) {
      const auto res = ctx_.store.result(tr.run_id);
      const std::string outcome = res ? res->outcome : "";
      if (outcome == wetcontract::kOutcomeUndetermined) {
        return fail(c, fmt::format("trial {} at F_e = {}: verdict undetermined (a column bin at "
                                   "x = 0 or L/2 stayed empty; raise output.bin_width)",
                                   tr.run_id, f));
      }
      (outcome == wetcontract::kOutcomeArrested ? arrested : fluid).push_back(f);
    }
    std::vector<double> next;
    std::vector<const BisectionTrial*> extend;  // fluid trials to run twice as long
    if (trials.empty()) {
      next = first_trials(b.low, b.high, b.tolerance, c.trials_per_round);
    } else {
      // Fluid below an arrested force only says "not arrested yet": extend it first.
      const double top_arrested =
          arrested.empty() ? -1 : *std::max_element(arrested.begin(), arrested.end());
      std::map<double, int> fluid_extensions;
      for (double f : fluid) fluid_extensions[f] = latest.at(f).extension;
      for (double f : fluid_to_extend(arrested, fluid_extensions, b.max_extensions)) {
        extend.push_back(&latest.at(f));
      }
      const BisectionStep s = next_trials(arrested, fluid, b.tolerance, c.trials_per_round);
      if (extend.empty() && s.non_monotone > 0) {
        c.note = fmt::format(
            "non-monotone: {} fluid trial(s) below the arrested F_e = {:.6g} still flowed after "
            "{} extension(s); bracket trusting arrest [{:.6g}, {:.6g}], trusting the fluid "
            "trials [{:.6g}, {:.6g}]",
            s.non_monotone, top_arrested, b.max_extensions, s.low, s.high, s.fluid_low,
            s.fluid_high);
      }
      if (extend.empty() && s.closed) {
        // Where `duration` is short for this L, the fluid end must also flow for longer.
        const BisectionTrial& end = latest.at(s.high);
        if (end.extension < b.confirm_extensions) {
          extend.push_back(&end);
        } else {
          c.state = ChainState::kClosed;
          c.low = s.low;
          c.high = s.high;
          ctx_.store.upsert_chain(ctx_.study_id, c);
          say(c, fmt::format("F_s in [{:.6g}, {:.6g}] after {} rounds, {} trials", c.low, c.high,
                             c.rounds, trials.size()));
          return;
        }
      }
      if (extend.empty()) {
        if (!fluid.empty() && s.low > 0) {
          c.low = s.low;
          c.high = s.high;
        }
        next = s.next;
      }
    }
    if (c.rounds >= b.max_rounds) {
      return fail(c, fmt::format("no bracket within tolerance {} after {} rounds ({} arrested, {} "
                                 "fluid)",
                                 b.tolerance, c.rounds, arrested.size(), fluid.size()));
    }
    std::vector<json> specs, points;
    std::vector<BisectionTrial> planned;
    for (double x : next) {
      specs.push_back(trial_spec(t, x));
      points.push_back(t.point);
      planned.push_back({"", x, c.rounds, 0});
    }
    std::vector<std::string> sources;
    for (const BisectionTrial* tr : extend) {
      specs.push_back(trial_spec(t, tr->F_e, b.duration * std::ldexp(1.0, tr->extension + 1)));
      points.push_back(t.point);
      planned.push_back({"", tr->F_e, c.rounds, tr->extension + 1});
      sources.push_back(tr->run_id);
    }
    const std::vector<PlannedRun> runs =
        plan_specs(specs, points, ctx_.wetsim, fmt::format("study {}: bisection", ctx_.study.file));
    ctx_.store.transaction([&] {
      register_runs(ctx_.store, ctx_.study_id, runs);
      for (std::size_t k = 0; k < runs.size(); ++k) {
        planned[k].run_id = runs[k].run_id;
        if (k >= next.size()) {
          ctx_.store.add_continuation(
              {runs[k].run_id, sources[k - next.size()], planned[k].extension});
        }
        ctx_.store.add_trial(ctx_.study_id, c.chain, planned[k]);
      }
      c.rounds += 1;
      ctx_.store.upsert_chain(ctx_.study_id, c);
    });
    std::string forces;
    for (double x : next) forces += fmt::format(" {:.6g}", x);
    for (const BisectionTrial& p : planned) {
      if (p.extension > 0)
        forces += fmt::format(" {:.6g} (extended to {:g} tau)", p.F_e,
                              b.duration * std::ldexp(1.0, p.extension));
    }
    say(c, fmt::format("round {}: F_e ={}", c.rounds - 1, forces));
  }

  void fail(BisectionChain& c, const std::string& why) {
    c.state = ChainState::kFailed;
    c.note = why;
    ctx_.store.upsert_chain(ctx_.study_id, c);
    say(c, c.note);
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
  // Arrest is absorbing, so an arrested trial is the stronger verdict: F_s lies above the
  // highest arrested force, and fluid trials below it (the caller extended them as far as
  // allowed) are counted, not used. The bracket trusting them is kept for the report.
  const double top_arrested =
      arrested.empty() ? -1 : *std::max_element(arrested.begin(), arrested.end());
  double hi = -1, fluid_hi = *std::min_element(fluid.begin(), fluid.end());
  for (double f : fluid) {
    if (f > top_arrested) {
      hi = hi < 0 ? f : std::min(hi, f);
    } else {
      ++s.non_monotone;
    }
  }
  s.fluid_high = fluid_hi;
  s.fluid_low = 0;
  for (double a : arrested) {
    if (a < fluid_hi) s.fluid_low = std::max(s.fluid_low, a);
  }
  if (hi < 0) {  // the highest trial arrested: F_s lies above; widen upward
    s.next = {on_grid(2 * top, tolerance)};
    return s;
  }
  if (top_arrested < 0) {  // fluid everywhere tried: widen downward
    s.next = {on_grid(hi / 2, tolerance)};
    s.high = hi;
    return s;
  }
  const double lo = top_arrested;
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

std::vector<double> first_trials(double low, double high, double tolerance, int k) {
  std::vector<double> next = {on_grid(low, tolerance), on_grid(high, tolerance)};
  for (double x : cuts(low, high, k, tolerance)) next.push_back(x);
  return next;
}

std::vector<double> fluid_to_extend(const std::vector<double>& arrested,
                                    const std::map<double, int>& fluid_extensions,
                                    int max_extensions) {
  std::vector<double> out;
  if (arrested.empty()) return out;
  const double top = *std::max_element(arrested.begin(), arrested.end());
  for (const auto& [f, ext] : fluid_extensions) {
    if (f < top && ext < max_extensions) out.push_back(f);
  }
  return out;
}

std::unique_ptr<AdaptivePlan> make_bisection_plan(const PlanContext& ctx) {
  return std::make_unique<BisectionPlan>(ctx);
}

}  // namespace wetsweep
