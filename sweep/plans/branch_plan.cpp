#include "plans/branch_plan.h"

#include <fmt/format.h>

#include <map>
#include <set>

#include "contract/result_document.h"
#include "contract/run_folder_files.h"
#include "study/registration.h"
#include "study/spec_oracle.h"

namespace wetsweep {
namespace {

using nlohmann::json;
using wetstore::RunState;

std::string snapshot_of(const std::string& parent_id) {
  return "../" + parent_id + "/" + wetcontract::kRunFile;
}

class BranchPlan final : public AdaptivePlan {
 public:
  explicit BranchPlan(const PlanContext& ctx) : ctx_(ctx), b_(*ctx.study.branches) {}

  // Every advance links this study's branches (planned by content: the parent, this study's
  // branch forcing and noise, index 0 .. count-1), registering those not yet in the store.
  // Branches another study made from the same parent with other settings are other runs and
  // stay out; a count lowered since keeps its extra branches stored but out of the study.
  void advance() override {
    for (const auto& r : ctx_.store.runs(ctx_.study_id)) {
      if (ctx_.store.branch(r.run_id)) continue;  // a branch, not a parent
      if (r.state != RunState::kDone) continue;
      const auto res = ctx_.store.result(r.run_id);
      if (!res) continue;
      // A solidified parent: its ramp down found F_s and it ended arrested (a quench after
      // a ramp that never solidified would also end at rest, but not in a state the ramp
      // made solid).
      if (!res->F_s || res->outcome != wetcontract::kOutcomeArrested) {
        if (warned_.insert(r.run_id).second) {
          say(
              fmt::format("parent {} {} did not solidify: no state to branch from (ramp "
                          "further down)",
                          r.run_id, r.point_json));
        }
        continue;
      }
      auto planned = planned_.find(r.run_id);
      if (planned == planned_.end()) {  // wetsim is asked once per parent and session
        std::vector<json> specs, points;
        const json parent = json::parse(r.spec_json);
        for (int k = 0; k < b_.count; ++k) {
          specs.push_back(branch_spec(parent, r.run_id, b_, k));
          points.push_back(json::parse(r.point_json));
        }
        planned =
            planned_
                .emplace(r.run_id,
                         plan_specs(specs, points, ctx_.wetsim,
                                    fmt::format("study {}: branches.forcing", ctx_.study.file)))
                .first;
      }
      const std::vector<PlannedRun>& runs = planned->second;
      int added = 0;
      ctx_.store.transaction([&] {
        added = register_runs(ctx_.store, ctx_.study_id, runs);
        for (int k = 0; k < b_.count; ++k) {
          ctx_.store.add_branch(
              {runs[k].run_id, r.run_id, snapshot_of(r.run_id), b_.snapshot_frame, k});
        }
      });
      if (added > 0) {
        say(fmt::format("{} branches from the solidified end of {} {}", added, r.run_id,
                        r.point_json));
      }
    }
  }

 private:
  PlanContext ctx_;
  BranchSettings b_;
  std::set<std::string> warned_;
  std::map<std::string, std::vector<PlannedRun>> planned_;  // parent -> its branches here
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
  for (const char* k : {"arrest_rupture_rate_per_disk", "arrest_dvy"}) {
    if (!forcing.contains(k)) forcing[k] = parent_canonical["forcing"][k];
  }
  spec["forcing"] = forcing;
  return spec;
}

std::unique_ptr<AdaptivePlan> make_branch_plan(const PlanContext& ctx) {
  return std::make_unique<BranchPlan>(ctx);
}

}  // namespace wetsweep
