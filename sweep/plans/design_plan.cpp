#include "plans/design_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "plans/design_step.h"
#include "plans/point_trials.h"
#include "study/registration.h"
#include "study/spec_oracle.h"

namespace wetsweep {
namespace {

using nlohmann::json;
using wetstore::BisectionChain;
using wetstore::ChainState;

class DesignPlan final : public AdaptivePlan {
 public:
  explicit DesignPlan(const PlanContext& ctx) : ctx_(ctx) {
    for (PlannedRun& t : plan_runs(ctx_.study, ctx_.wetsim)) {
      const std::string point = t.point.dump();
      const auto seed = static_cast<std::int64_t>(t.seed);
      points_[point][seed] = std::move(t);
    }
    // The design draws seeds first, first + 1, ... (design_step.h): the pool must be a range.
    for (const auto& [point, seeds] : points_) {
      const std::int64_t first = seeds.begin()->first, last = seeds.rbegin()->first;
      if (last - first + 1 != static_cast<std::int64_t>(seeds.size())) {
        throw StudyError(fmt::format(
            "study {}: axes.preparation.seed: a design draws its seeds in order, so they must be a "
            "range without gaps (got {} seeds from {} to {} at {})",
            ctx_.study.file, seeds.size(), first, last, point));
      }
      if (static_cast<int>(seeds.size()) < ctx_.study.design->min_seeds) {
        throw StudyError(fmt::format(
            "study {}: design.min_seeds: {} seeds asked for, but the seed axis gives only {} at {}",
            ctx_.study.file, ctx_.study.design->min_seeds, seeds.size(), point));
      }
    }
  }

  void advance() override {
    std::map<std::string, std::vector<BisectionChain>> chains;
    for (const BisectionChain& c : ctx_.store.chains(ctx_.study_id)) {
      if (c.chain.rfind(wetstore::kDesignChainPrefix, 0) == 0) chains[c.point_json].push_back(c);
    }
    const std::map<std::string, PointTrials> trials = trials_by_point(ctx_.store, ctx_.study_id);
    const int per_point = std::max<int>(1, ctx_.jobs / std::max<std::size_t>(1, points_.size()));
    for (const auto& [point, seeds] : points_) {
      const auto t = trials.find(point);
      step_point(point, seeds, chains[point], t == trials.end() ? PointTrials{} : t->second,
                 per_point);
    }
  }

 private:
  void step_point(const std::string& point, const std::map<std::int64_t, PlannedRun>& seeds,
                  std::vector<BisectionChain> chains, const PointTrials& trials, int per_point) {
    for (const BisectionChain& c : chains) {
      for (const auto& tr : ctx_.store.trials(ctx_.study_id, c.chain)) {
        ctx_.store.link_run(ctx_.study_id, tr.run_id, c.point_json);
      }
    }
    if (!trials.failed.empty() || !trials.undetermined.empty()) {
      const std::string why =
          !trials.failed.empty()
              ? "a trial failed: " + trials.failed.front()
              : fmt::format(
                    "trial {}: verdict undetermined (a column bin at x = 0 or L/2 stayed "
                    "empty; raise output.bin_width)",
                    trials.undetermined.front());
      for (BisectionChain& c : chains) {
        if (c.state == ChainState::kFailed) continue;
        c.state = ChainState::kFailed;
        c.note = why;
        ctx_.store.upsert_chain(ctx_.study_id, c);
      }
      return say(point, why);
    }
    const PlannedRun& first = seeds.begin()->second;
    const BisectionSettings& b = *first.bisection;
    DesignSettings s;
    s.low = b.low;
    s.high = b.high;
    s.duration = b.duration;
    s.arrested_time = b.arrested_time;
    s.target = ctx_.study.design->target;
    s.budget_tau = ctx_.study.design->budget_tau;
    s.min_seeds = ctx_.study.design->min_seeds;
    s.first_seed = seeds.begin()->first;
    s.max_seeds = static_cast<int>(seeds.size());
    // The width is fixed at the point's first round (kept with its chains), so a resume with
    // other --jobs plans the same trials.
    const int width = chains.empty() ? per_point : chains.front().trials_per_round;
    const int free = std::max(0, width - static_cast<int>(trials.running.size()));
    const DesignStep step = next_design_trials(trials.done, trials.running, s, free);
    if (step.finished) {
      bool changed = false;
      for (BisectionChain& c : chains) {
        if (c.state == ChainState::kClosed && c.note == step.why) continue;
        c.state = ChainState::kClosed;
        c.note = step.why;
        ctx_.store.upsert_chain(ctx_.study_id, c);
        changed = true;
      }
      if (changed) say(point, step.why);
      return;
    }
    if (step.next.empty()) return;
    std::vector<json> specs, points;
    for (const PlannedTrial& p : step.next) {  // inside the pool: max_seeds is its size
      const PlannedRun& t = seeds.at(p.seed);
      specs.push_back(trial_spec(t, p.F));
      points.push_back(t.point);
    }
    const std::vector<PlannedRun> runs =
        plan_specs(specs, points, ctx_.wetsim, fmt::format("study {}: design", ctx_.study.file));
    int round = 0;
    for (const BisectionChain& c : chains) round = std::max(round, c.rounds);
    ctx_.store.transaction([&] {
      register_runs(ctx_.store, ctx_.study_id, runs);
      for (std::size_t k = 0; k < runs.size(); ++k) {
        const PlannedTrial& p = step.next[k];
        const PlannedRun& t = seeds.at(p.seed);
        const std::string key = std::string(wetstore::kDesignChainPrefix) + t.run_id;
        auto it = std::find_if(chains.begin(), chains.end(),
                               [&](const BisectionChain& c) { return c.chain == key; });
        if (it == chains.end()) {
          BisectionChain c;
          c.chain = key;
          c.point_json = t.point.dump();
          c.seed = p.seed;
          c.state_point = t.state_point;
          c.trials_per_round = width;
          c.tolerance = design_grid(s);
          c.low = s.low;
          c.high = s.high;
          chains.push_back(c);
          it = chains.end() - 1;
        }
        it->state = ChainState::kOpen;
        it->note.clear();
        ctx_.store.add_trial(ctx_.study_id, key, {runs[k].run_id, p.F, round, 0});
      }
      for (BisectionChain& c : chains) {
        c.rounds = round + 1;
        ctx_.store.upsert_chain(ctx_.study_id, c);
      }
    });
    std::string forces;
    for (const PlannedTrial& p : step.next)
      forces += fmt::format(" seed {} at {:.6g};", p.seed, p.F);
    say(point, fmt::format("round {}:{} {}", round, forces, step.why));
  }

  void say(const std::string& point, const std::string& what) {
    AdaptivePlan::say(fmt::format("design {}: {}", point, what));
  }

  PlanContext ctx_;
  std::map<std::string, std::map<std::int64_t, PlannedRun>> points_;  // point -> seed -> template
};

}  // namespace

std::unique_ptr<AdaptivePlan> make_design_plan(const PlanContext& ctx) {
  return std::make_unique<DesignPlan>(ctx);
}

}  // namespace wetsweep
