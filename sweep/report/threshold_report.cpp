#include "report/threshold_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "estimate/survival.h"
#include "estimate/threshold_fit.h"
#include "plans/point_trials.h"
#include "report/fs_table.h"
#include "report/trials_csv.h"

namespace wetsweep {
namespace {

using nlohmann::json;

// A bound as JSON: null where the data leave it open (never a made-up number).
json bound(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// What [F_s_low, F_s_high] is, said once for every consumer (results, collapse, figures, the
// report, pandas): only a fitted model's interval is a 95 % interval.
constexpr const char* kStatisticalInterval =
    "95 % profile likelihood, cutoff calibrated to the seeds (docs/estimating_Fs.md)";
constexpr const char* kPosteriorInterval =
    "95 %: the reference posterior (flat in mu and log s) at 96 %, the level calibrated to cover "
    "95 % with one trial per packing (docs/estimating_Fs.md)";
constexpr const char* kBracketedT =
    "95 % or more: Student's t over the seeds, widened to every placement of each seed's "
    "threshold within its bracket (the model could not be fitted: see note; "
    "docs/estimating_Fs.md)";
constexpr const char* kBracketHull =
    "none: the hull of the seeds' brackets, not a statistical interval (see note)";

std::string num(const json& v, const char* f = "{:.5g}") {
  return v.is_number() ? fmt::format(fmt::runtime(f), v.get<double>()) : "-";
}

}  // namespace

json estimate_json(const ThresholdEstimate& e, const std::string& quantity) {
  json j = {{"T", e.horizon}, {"seeds", e.seeds}, {"trials", e.trials}, {"method", e.method}};
  j["statistical"] = e.statistical;
  if (e.has_estimate) {
    j[quantity] = e.Fs;
    j[quantity + "_low"] = e.Fs_low;
    j[quantity + "_high"] = e.Fs_high;
    j["interval"] = !e.statistical                      ? kBracketHull
                    : e.method == kBracketedTMethod      ? kBracketedT
                    : e.method == "reference posterior" ? kPosteriorInterval
                                                        : kStatisticalInterval;
  } else {
    j[quantity] = nullptr;
  }
  if (e.has_sigma) {
    j["sigma"] = e.sigma;
    j["sigma_low"] = e.sigma_low;
    j["sigma_high"] = bound(e.sigma_high);
  }
  if (e.noise_fitted) j["within_seed_noise"] = e.noise;
  if (!e.note.empty()) j["note"] = e.note;
  return j;
}

json brackets_json(const ThresholdEstimate& e) {
  json out = json::array();
  for (const SeedBracket& b : e.brackets) {
    out.push_back({{"seed", b.seed},
                   {"low", bound(b.low)},
                   {"high", bound(b.high)},
                   {"trials", b.trials},
                   {"non_monotone", b.non_monotone}});
  }
  return out;
}

namespace {

json survival_json(const std::vector<ThresholdTrial>& trials) {
  json out = json::array();
  for (const SurvivalCurve& c : survival_by_force(trials)) {
    json pts = json::array();
    for (const SurvivalPoint& p : c.points) {
      pts.push_back({{"t", p.t},
                     {"S", p.S},
                     {"low", p.low},
                     {"high", p.high},
                     {"at_risk", p.at_risk},
                     {"arrested", p.arrested},
                     {"censored", p.censored}});
    }
    out.push_back({{"F_e", c.F}, {"trials", c.trials}, {"points", pts}});
  }
  return out;
}

}  // namespace

std::set<std::string> withheld_ids(const std::map<std::string, std::string>& withheld) {
  std::set<std::string> ids;
  for (const auto& [id, why] : withheld) ids.insert(id);
  return ids;
}

std::string fallback_mark(const json& model) {
  return model.value("statistical", false)
             ? ""
             : "NO STATISTICAL INTERVAL (brackets): " + model.value("note", std::string());
}

json threshold_point_json(const std::vector<ThresholdTrial>& trials) {
  const HorizonEstimates h = estimate_over_horizons(trials);
  json j = estimate_json(h.at[h.headline]);
  j["T_max"] = h.T_max;
  j["converged_in_T"] = h.converged;
  if (!h.converged) j["convergence_note"] = h.convergence_note;
  j["by_T"] = json::array();
  for (const ThresholdEstimate& e : h.at) j["by_T"].push_back(estimate_json(e));
  j["seed_brackets"] = brackets_json(h.at[h.headline]);
  j["survival"] = survival_json(trials);
  return j;
}

// A ramp run's F_s bracket [low, high] (the last step it flowed at, the first it arrested at)
// as the threshold model's data: its seed arrested at low and flowed at high. Its hold times do
// not answer "arrested by T" for a T of our choosing, so these points get one estimate, at the
// ramp's own resolution, and no F_s(T).
std::map<std::string, std::vector<ThresholdTrial>> ramp_brackets(
    const wetstore::Store& store, std::int64_t study_id, const std::set<std::string>& withheld) {
  std::map<std::string, wetstore::RunResult> results;
  for (auto& r : store.results(study_id)) results[r.run_id] = r;
  std::map<std::string, std::vector<ThresholdTrial>> out;
  for (const wetstore::RunRecord& run : store.runs(study_id)) {
    if (withheld.count(run.run_id) || run.state != wetstore::RunState::kDone) continue;
    const auto r = results.find(run.run_id);
    if (r == results.end() || !r->second.F_s) continue;
    const wetstore::CriticalValue& c = *r->second.F_s;
    if (!(c.high > c.low)) continue;
    const std::int64_t s = run.seed;
    out[run.point_json].push_back({s, c.low, 1, true, 0});
    out[run.point_json].push_back({s, c.high, 1, false, -1});
  }
  return out;
}

FitOptions model_fit_options(const PointModelData& d) {
  FitOptions options;
  options.one_bracket_per_trajectory = d.ramp;
  return options;
}

std::map<std::string, PointModelData> point_model_data(
    const wetstore::Store& store, std::int64_t study_id,
    const std::map<std::string, std::string>& withheld) {
  std::map<std::string, PointModelData> out;
  for (auto& [point, trials] : ramp_brackets(store, study_id, withheld_ids(withheld)))
    out[point] = {std::move(trials), 1.0, true};
  for (const auto& [point, p] : trials_by_point(store, study_id, withheld_ids(withheld))) {
    if (p.done.empty()) continue;
    double T_max = 0;
    for (const ThresholdTrial& t : p.done) T_max = std::max(T_max, t.length);
    out[point] = {p.done, T_max, false, p.running.size(), p.worker_seconds};
  }
  return out;
}

std::map<std::string, json> threshold_points(const wetstore::Store& store, std::int64_t study_id,
                                             const std::map<std::string, std::string>& withheld) {
  std::map<std::string, json> out;
  for (const auto& [point, d] : point_model_data(store, study_id, withheld)) {
    if (d.ramp) {
      const ThresholdEstimate e = estimate_threshold(d.trials, d.horizon, model_fit_options(d));
      json j = estimate_json(e);
      j.erase("T");
      j["source"] = "ramp brackets: each seed's F_s between the step it flowed at and the next";
      j["converged_in_T"] = true;
      j["by_T"] = json::array();
      j["seed_brackets"] = brackets_json(e);
      out[point] = j;
      continue;
    }
    json j = threshold_point_json(d.trials);
    j["running"] = d.running;
    j["worker_seconds"] = d.worker_seconds;
    out[point] = j;
  }
  return out;
}

void print_trials_csv(const wetstore::Store& store, std::int64_t study_id,
                      const std::map<std::string, std::string>& withheld, std::ostream& out) {
  std::map<std::string, std::vector<ThresholdTrial>> by_point;
  for (const auto& [point, p] : trials_by_point(store, study_id, withheld_ids(withheld))) {
    by_point[point] = p.done;
  }
  write_trials_csv(by_point, out);
}

std::string point_axes_text(const json& point) {
  std::string s;
  if (point.is_object()) {
    for (const auto& [key, value] : point.items()) {
      std::string name = key.substr(key.rfind('.') == std::string::npos ? 0 : key.rfind('.') + 1);
      if (name == "epsilon") name = "eps";
      s += fmt::format("{}{} {}", s.empty() ? "" : " ", name,
                       value.is_number() ? fmt::format("{:g}", value.get<double>()) : value.dump());
    }
  }
  return s.empty() ? "-" : s;
}

void print_threshold_table(const std::map<std::string, json>& points, std::ostream& out,
                           const std::map<std::string, std::string>& labels) {
  if (points.empty()) return;
  out << "F_s by the threshold model over all trials of each point (95 % interval; sigma: the "
         "spread over seeds with its 95 % interval; docs/estimating_Fs.md)\n";
  out << fmt::format("  {:<28} {:>10} {:>23} {:>24} {:>5} {:>6} {:>7}  {}\n", "point", "F_s",
                     "[low, high]", "sigma", "seeds", "trials", "T_max", "");
  // In the order of the axes' values (JSON objects compare key by key, numbers as numbers),
  // not of their text (0.65, 0.75, 0.7).
  std::vector<std::pair<json, const std::pair<const std::string, json>*>> order;
  for (const auto& entry : points) {
    order.emplace_back(json::parse(entry.first, nullptr, false), &entry);
  }
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [parsed, entry] : order) {
    const std::string& point = entry->first;
    const json& j = entry->second;
    const auto named = labels.find(point);
    const std::string label = named != labels.end() ? named->second : point_axes_text(parsed);
    const std::string interval =
        j["F_s"].is_number() ? fmt::format("[{}, {}]", num(j["F_s_low"]), num(j["F_s_high"])) : "-";
    std::string mark = fallback_mark(j);
    if (j.value("within_seed_noise", 0.0) > 0)
      mark += fmt::format("within-seed noise w = {:.2g} (profiled beside sigma)",
                          j["within_seed_noise"].get<double>());
    if (!j["converged_in_T"].get<bool>())
      mark += (mark.empty() ? "" : "; ") + std::string("NOT CONVERGED IN T");
    if (j.contains("source")) mark += (mark.empty() ? "" : "; ") + std::string("ramp brackets");
    out << fmt::format("  {:<28} {:>10} {:>23} {:>24} {:>5} {:>6} {:>7}  {}\n", label,
                       num(j["F_s"]), interval, sigma_text(j), j["seeds"].get<int>(),
                       j["trials"].get<int>(), j.contains("T_max") ? num(j["T_max"], "{:g}") : "-",
                       mark);
    if (j["by_T"].empty()) continue;
    out << "    F_s(T):" << by_T_text(j) << "\n";
  }
}

}  // namespace wetsweep
