// Gathering a study's results from the store: its state points, its runs with their roles
// (bisection trial, extension, branch) and its bisection chains with their trials.
#include "report/results_view.h"

#include <fmt/format.h>

#include <set>

#include <map>

#include "report/fluidization.h"
#include "report/hysteresis.h"
#include "report/reports.h"
#include "report/threshold_report.h"

namespace wetsweep {
namespace {

using nlohmann::json;

using ResultsByRun = std::map<std::string, wetstore::RunResult>;
using TrialsByRun = std::map<std::string, wetstore::BisectionTrial>;

// One chain with its trials; records each trial under its run id in *trial_of.
json chain_json(const wetstore::Store& store, std::int64_t id, const wetstore::BisectionChain& c,
                const ResultsByRun& results, const std::map<std::string, std::string>& withheld,
                TrialsByRun* trial_of) {
  json tj = json::array();
  std::string withheld_trial;
  for (const auto& t : store.trials(id, c.chain)) {
    (*trial_of)[t.run_id] = t;
    if (withheld.count(t.run_id)) withheld_trial = t.run_id;
    const auto res = results.find(t.run_id);
    tj.push_back({{"run_id", t.run_id},
                  {"F_e", t.F_e},
                  {"round", t.round},
                  {"extension", t.extension},
                  {"outcome", res == results.end() ? "pending" : res->second.outcome}});
  }
  json cj = {{"chain", c.chain},
             {"point", json::parse(c.point_json)},
             {"seed", c.seed},
             {"state", wetstore::to_string(c.state)},
             {"low", c.low},
             {"high", c.high},
             {"tolerance", c.tolerance},
             {"rounds", c.rounds},
             {"trials_per_round", c.trials_per_round},
             {"trials", tj}};
  if (!withheld_trial.empty()) {
    cj["withheld"] = fmt::format("its trial {} fails verification", withheld_trial);
  } else if (c.state == wetstore::ChainState::kClosed) {
    cj["F_s"] = c.midpoint();
  }
  if (!c.note.empty()) cj["note"] = c.note;
  return cj;
}

// A study's branches and continuations, read once for all its runs.
struct Lineage {
  std::map<std::string, wetstore::Branch> branches;
  std::map<std::string, wetstore::Continuation> continuations;
};

json run_json(const Lineage& lineage, const wetstore::RunRecord& r, const ResultsByRun& results,
              const TrialsByRun& trial_of, const std::map<std::string, std::string>& withheld) {
  json j = {{"run_id", r.run_id},
            {"point", json::parse(r.point_json)},
            {"state", wetstore::to_string(r.state)},
            {"attempts", r.attempts},
            {"wall_seconds", r.wall_seconds},
            {"started_at", r.started_at},
            {"finished_at", r.finished_at}};
  j["seed"] = r.seed;
  const auto result = results.find(r.run_id);
  if (const auto w = withheld.find(r.run_id); w != withheld.end()) {
    j["withheld"] = w->second;  // and no forces: they are not reported
  } else if (result != results.end()) {
    if (result->second.F_s) j["F_s"] = result->second.F_s->estimate;
    if (result->second.F_f) j["F_f"] = result->second.F_f->estimate;
  }
  if (const auto t = trial_of.find(r.run_id); t != trial_of.end()) {
    j["trial_F_e"] = t->second.F_e;
    j["round"] = t->second.round;
    if (result != results.end()) j["outcome"] = result->second.outcome;
  }
  if (const auto c = lineage.continuations.find(r.run_id); c != lineage.continuations.end()) {
    j["continues"] = c->second.source_run_id;  // an extended trial
    j["extension"] = c->second.extension;
  }
  if (const auto b = lineage.branches.find(r.run_id); b != lineage.branches.end()) {
    j["parent"] = b->second.parent_run_id;
    j["branch"] = b->second.branch;
    j["snapshot_file"] = b->second.snapshot_file;
  }
  if (!r.error.empty()) j["error"] = r.error;
  return j;
}

}  // namespace

ResultsView gather_results(const wetstore::Store& store, std::int64_t study_id,
                           const std::string& study, ReportedPoints reported) {
  ResultsView v;
  v.study = study;
  v.points = std::move(reported.points);
  v.withheld = std::move(reported.withheld);
  const auto runs = store.runs(study_id);
  ResultsByRun results;
  for (auto& r : store.results(study_id)) results[r.run_id] = r;

  TrialsByRun trial_of;
  v.chains_json = json::array();
  for (const auto& c : store.chains(study_id)) {
    v.chains_json.push_back(chain_json(store, study_id, c, results, v.withheld, &trial_of));
  }
  v.threshold = threshold_points(store, study_id, v.withheld);
  v.fluidization = fluidization_points(store, study_id, v.withheld);
  v.rows = run_rows(runs, results, v.withheld);
  std::set<std::string> trials;
  for (const auto& [id, t] : trial_of) trials.insert(id);
  v.fixed_force = fixed_force_points(v.rows, trials);
  std::map<std::string, double> wall_of_point;  // what each point cost, in worker seconds
  for (const auto& r : runs) wall_of_point[r.point_json] += r.wall_seconds;
  const auto hysteresis = hysteresis_points(runs, results, v.withheld);
  v.points_json = json::array();
  for (const auto& p : v.points) {
    json j = state_point_json(p);
    j["wall_seconds"] = wall_of_point[p.point_json];
    if (const auto t = v.threshold.find(p.point_json); t != v.threshold.end()) {
      j["threshold_model"] = t->second;
    }
    if (const auto f = v.fluidization.find(p.point_json); f != v.fluidization.end()) {
      j["fluidization_model"] = f->second;
    }
    if (const auto f = v.fixed_force.find(p.point_json); f != v.fixed_force.end()) {
      j["fixed_force"] = f->second;
    }
    if (const auto h = hysteresis.find(p.point_json); h != hysteresis.end()) {
      j["hysteresis"] = h->second;
    }
    v.points_json.push_back(j);
  }
  v.runs_json = json::array();
  const Lineage lineage{store.branches_in(study_id), store.continuations_in(study_id)};
  for (const auto& r : runs)
    v.runs_json.push_back(run_json(lineage, r, results, trial_of, v.withheld));
  return v;
}

}  // namespace wetsweep
