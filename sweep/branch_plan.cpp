#include "branch_plan.h"

#include <fmt/format.h>

#include <set>

#include "registration.h"
#include "spec_oracle.h"

namespace wetsweep {
namespace {

using nlohmann::json;
using wetstore::RunState;

std::string snapshot_of(const std::string& parent_id) { return "../" + parent_id + "/run.h5"; }

class BranchPlan final : public AdaptivePlan {
 public:
  explicit BranchPlan(const PlanContext& ctx) : ctx_(ctx), b_(*ctx.study.branches) {}

  void advance() override {
    for (const auto& r : ctx_.store.runs(ctx_.study_id)) {
      if (ctx_.store.branch(r.run_id)) continue;  // a branch, not a parent
      // The study holds branches 0 .. count-1; more of an older, larger count stay stored
      // (and come back if the count grows again) but leave the study.
      const auto have = ctx_.store.branches_of(r.run_id);
      int linked = 0;
      for (const auto& br : have) {
        if (br.branch >= b_.count) continue;
        ctx_.store.link_run(ctx_.study_id, br.run_id, r.point_json);
        ++linked;
      }
      if (linked >= b_.count || r.state != RunState::kDone) continue;
      const auto res = ctx_.store.result(r.run_id);
      if (!res) continue;
      const json result = json::parse(res->result_json);
      // A solidified parent: its ramp down found F_s and it ended arrested (a quench after
      // a ramp that never solidified would also end at rest, but not in a state the ramp
      // made solid).
      if (!res->F_s || result.value("final_state", std::string()) != "arrested") {
        if (warned_.insert(r.run_id).second) {
          say(
              fmt::format("parent {} {} did not solidify: no state to branch from (ramp "
                          "further down)",
                          r.run_id, r.point_json));
        }
        continue;
      }
      std::vector<json> specs, points;
      const json parent = json::parse(r.spec_json);
      for (int k = 0; k < b_.count; ++k) {
        specs.push_back(branch_spec(parent, r.run_id, b_, k));
        points.push_back(json::parse(r.point_json));
      }
      const auto runs = plan_specs(specs, points, ctx_.wetsim,
                                   fmt::format("study {}: branches.forcing", ctx_.study.file));
      ctx_.store.transaction([&] {
        register_runs(ctx_.store, ctx_.study_id, runs, ctx_.root);
        for (int k = 0; k < b_.count; ++k) {
          ctx_.store.add_branch(
              {runs[k].run_id, r.run_id, snapshot_of(r.run_id), b_.snapshot_frame, k});
        }
      });
      say(fmt::format("{} branches from the solidified end of {} {}", b_.count, r.run_id,
                      r.point_json));
    }
  }

  std::string news() override {
    std::string out;
    std::swap(out, news_);
    return out;
  }

 private:
  void say(const std::string& what) {
    news_ += (news_.empty() ? "wetsweep: " : "\nwetsweep: ") + what;
  }

  PlanContext ctx_;
  BranchSettings b_;
  std::set<std::string> warned_;
  std::string news_;
};

}  // namespace

json branch_spec(const json& parent_canonical, const std::string& parent_id,
                 const BranchSettings& b, int index) {
  json spec = parent_canonical;
  spec["preparation"] = {{"protocol", "snapshot"},
                         {"snapshot_file", snapshot_of(parent_id)},
                         {"snapshot_frame", b.snapshot_frame},
                         {"seed", index + 1},
                         {"velocity_noise", b.velocity_noise}};
  json forcing = b.forcing;
  // The arrest thresholds are the parent's unless the branches set their own.
  for (const char* k : {"arrest_rupture_rate", "arrest_dvy"}) {
    if (!forcing.contains(k)) forcing[k] = parent_canonical["forcing"][k];
  }
  spec["forcing"] = forcing;
  return spec;
}

std::unique_ptr<AdaptivePlan> make_branch_plan(const PlanContext& ctx) {
  return std::make_unique<BranchPlan>(ctx);
}

}  // namespace wetsweep
