#include "reports.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "eq15.h"
#include "progress_view.h"
#include "run_store.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetstore::RunState;

std::unique_ptr<wetstore::Store> open_existing(const std::string& db) {
  if (!fs::exists(db)) throw wetstore::StoreError(db + ": no such store");
  return wetstore::Store::open(db);
}

std::int64_t study_or_throw(const wetstore::Store& s, const std::string& name) {
  const auto id = s.study_id(name);
  if (!id) {
    std::string known;
    for (const auto& n : s.study_names()) known += (known.empty() ? "" : ", ") + n;
    throw wetstore::StoreError(fmt::format("{}: no study named '{}' (studies: {})", s.path(), name,
                                           known.empty() ? "none" : known));
  }
  return *id;
}

std::string num(double v, const char* f = "{:.5g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : "-";
}

}  // namespace

json state_point_json(const wetstore::PointSummary& p) {
  const wetstore::StatePoint& sp = p.state_point;
  const double eq = eq15_Fs(sp.phi, sp.epsilon, sp.L);
  json j = {{"point", json::parse(p.point_json)},
            {"phi", sp.phi},
            {"epsilon", sp.epsilon},
            {"L", sp.L},
            {"n_Fs", p.n_Fs},
            {"n_Ff", p.n_Ff},
            {"Fs_eq15", std::isfinite(eq) ? json(eq) : json(nullptr)}};
  if (p.n_Fs > 0) {
    j["Fs_mean"] = p.Fs_mean;
    j["Fs_se"] = p.Fs_se;
    j["Fs_L_over_8eps"] = p.Fs_mean * sp.L / (8.0 * sp.epsilon);
  }
  if (p.n_Ff > 0) {
    j["Ff_mean"] = p.Ff_mean;
    j["Ff_se"] = p.Ff_se;
  }
  return j;
}

int print_status(const std::string& db, const std::optional<std::string>& study,
                 std::ostream& out) {
  auto store = open_existing(db);
  const fs::path root = fs::absolute(db).parent_path();
  for (const std::string& name : store->study_names()) {
    if (study && name != *study) continue;
    const std::int64_t id = *store->study_id(name);
    const auto c = store->counts(id);
    out << fmt::format("study {}: pending {}, running {}, interrupted {}, done {}, failed {}\n",
                       name, c.at(RunState::kPending), c.at(RunState::kRunning),
                       c.at(RunState::kInterrupted), c.at(RunState::kDone),
                       c.at(RunState::kFailed));
    for (const auto& r : store->runs(id)) {
      if (r.state == RunState::kDone) continue;
      std::string line = fmt::format("  {} {:<11} attempts {} checkpoint at step {} {}", r.run_id,
                                     wetstore::to_string(r.state), r.attempts,
                                     r.last_checkpoint_step, r.point_json);
      if (const auto p = read_progress(root / r.run_id)) {
        line += fmt::format("  t = {:.0f} tau, {:.0f}% of planned steps, {:.3g} particle-steps/s",
                            p->forcing_time, 100 * p->fraction, p->particle_steps_per_second);
        if (r.state == RunState::kRunning) {
          line += fmt::format(", ETA at most {}", format_duration(p->eta_seconds_at_most));
        }
      }
      if (!r.error.empty()) line += "\n      " + r.error.substr(0, 300);
      out << line << "\n";
    }
  }
  return 0;
}

namespace {
// A trial's or run's verdict as stored (result.json's status of a fixed-force run).
const char* outcome_of(const std::string& status) {
  return status == "arrested" ? "arrested" : status == "undetermined" ? "undetermined" : "fluid";
}
}  // namespace

int print_results(const std::string& db, const std::string& study, Format format,
                  std::ostream& out) {
  auto store = open_existing(db);
  const std::int64_t id = study_or_throw(*store, study);
  const auto points = store->points(id);
  const auto runs = store->runs(id);
  std::map<std::string, wetstore::RunResult> results;
  for (auto& r : store->results(id)) results[r.run_id] = r;

  // Which chain each trial belongs to, and the chains themselves (bisection studies).
  std::map<std::string, std::pair<std::string, wetstore::BisectionTrial>> trial_of;
  json chains_json = json::array();
  for (const auto& c : store->chains(id)) {
    const auto trials = store->trials(id, c.chain);
    json tj = json::array();
    for (const auto& t : trials) {
      trial_of[t.run_id] = {c.chain, t};
      const auto res = results.find(t.run_id);
      tj.push_back({{"run_id", t.run_id},
                    {"F_e", t.F_e},
                    {"round", t.round},
                    {"extension", t.extension},
                    {"outcome", res == results.end() ? "pending" : outcome_of(res->second.status)}});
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
    if (c.state == wetstore::ChainState::kClosed) cj["F_s"] = c.midpoint();
    if (!c.note.empty()) cj["note"] = c.note;
    chains_json.push_back(cj);
  }
  json points_json = json::array(), runs_json = json::array();
  std::map<std::string, double> wall_of_point;  // what each point cost, in worker seconds
  for (const auto& r : runs) wall_of_point[r.point_json] += r.wall_seconds;
  for (const auto& p : points) {
    json j = state_point_json(p);
    j["wall_seconds"] = wall_of_point[p.point_json];
    points_json.push_back(j);
  }
  for (const auto& r : runs) {
    json j = {{"run_id", r.run_id},
              {"point", json::parse(r.point_json)},
              {"state", wetstore::to_string(r.state)},
              {"attempts", r.attempts},
              {"wall_seconds", r.wall_seconds},
              {"started_at", r.started_at},
              {"finished_at", r.finished_at}};
    const json spec = json::parse(r.spec_json);
    j["seed"] = spec["preparation"]["seed"];
    if (const auto it = results.find(r.run_id); it != results.end()) {
      if (it->second.F_s) j["F_s"] = it->second.F_s->estimate;
      if (it->second.F_f) j["F_f"] = it->second.F_f->estimate;
    }
    if (const auto t = trial_of.find(r.run_id); t != trial_of.end()) {
      j["trial_F_e"] = t->second.second.F_e;
      j["round"] = t->second.second.round;
      if (const auto it = results.find(r.run_id); it != results.end()) {
        j["outcome"] = outcome_of(it->second.status);
      }
    }
    if (const auto c = store->continuation(r.run_id)) {  // an extended trial
      j["continues"] = c->source_run_id;
      j["extension"] = c->extension;
    }
    if (const auto b = store->branch(r.run_id)) {
      j["parent"] = b->parent_run_id;
      j["branch"] = b->branch;
      j["snapshot_file"] = b->snapshot_file;
    }
    if (!r.error.empty()) j["error"] = r.error;
    runs_json.push_back(j);
  }

  if (format == Format::kJson) {
    json all = {{"study", study}, {"points", points_json}, {"runs", runs_json}};
    if (!chains_json.empty()) all["bisection_chains"] = chains_json;
    out << all.dump(2) << "\n";
    return 0;
  }
  if (format == Format::kCsv) {
    out << "phi,epsilon,L,n_Fs,Fs_mean,Fs_se,Fs_L_over_8eps,Fs_eq15,n_Ff,Ff_mean,Ff_se\n";
    for (const auto& p : points_json) {
      auto f = [&](const char* k) { return p.contains(k) && !p[k].is_null() ? p[k].dump() : ""; };
      out << fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", f("phi"), f("epsilon"), f("L"),
                         f("n_Fs"), f("Fs_mean"), f("Fs_se"), f("Fs_L_over_8eps"), f("Fs_eq15"),
                         f("n_Ff"), f("Ff_mean"), f("Ff_se"));
    }
    return 0;
  }
  out << fmt::format(
      "study {}: F_s and F_f per state point (mean +- standard error over n "
      "runs), beside Eq. (15) with B = {}, phi_rcp = {}\n",
      study, kPaperB, kPaperPhiRcp);
  out << fmt::format("{:>6} {:>8} {:>6} {:>3} {:>10} {:>9} {:>11} {:>10} {:>3} {:>10} {:>9}\n",
                     "phi", "eps", "L", "n", "F_s", "+-", "F_sL/8eps", "Eq.15", "n", "F_f", "+-");
  for (const auto& p : points) {
    const wetstore::StatePoint& sp = p.state_point;
    const double eq = eq15_Fs(sp.phi, sp.epsilon, sp.L);
    out << fmt::format(
        "{:>6.3f} {:>8.4g} {:>6.4g} {:>3} {:>10} {:>9} {:>11} {:>10} {:>3} {:>10} {:>9}\n", sp.phi,
        sp.epsilon, sp.L, p.n_Fs, p.n_Fs ? num(p.Fs_mean) : "-",
        p.n_Fs ? num(p.Fs_se, "{:.2g}") : "-",
        p.n_Fs ? num(p.Fs_mean * sp.L / (8 * sp.epsilon), "{:.3f}") : "-", num(eq), p.n_Ff,
        p.n_Ff ? num(p.Ff_mean) : "-", p.n_Ff ? num(p.Ff_se, "{:.2g}") : "-");
  }
  if (!chains_json.empty()) {
    out << fmt::format(
        "bisection chains ({}): bracket [low, high], arrested at low, fluid at high (trials: a "
        "arrested, f fluid, u undetermined, ? running; +k: extended k times, each doubling the "
        "duration)\n",
        chains_json.size());
    for (const auto& c : chains_json) {
      std::string forces;
      for (const auto& t : c["trials"]) {
        // 0.0085a arrested, 0.009f fluid, 0.009f+1 the same trial after one extension
        // (twice the duration), u undetermined, ? still running.
        const int ext = t["extension"].get<int>();
        forces += fmt::format(" {}{}{}", num(t["F_e"].get<double>()),
                              t["outcome"] == "arrested"       ? "a"
                              : t["outcome"] == "fluid"        ? "f"
                              : t["outcome"] == "undetermined" ? "u"
                                                               : "?",
                              ext > 0 ? fmt::format("+{}", ext) : "");
      }
      out << fmt::format(
          "  seed {:<3} {:<6} [{}, {}] F_s {} rounds {} trials:{} {}{}\n", c["seed"].dump(),
          c["state"].get<std::string>(), num(c["low"].get<double>()), num(c["high"].get<double>()),
          c.contains("F_s") ? num(c["F_s"].get<double>()) : "-", c["rounds"].get<int>(), forces,
          c["point"].dump(), c.contains("note") ? "  note: " + c["note"].get<std::string>() : "");
    }
  }
  out << fmt::format("runs ({}):\n", runs_json.size());
  for (const auto& r : runs_json) {
    std::string role;
    if (r.contains("trial_F_e")) {
      role = fmt::format(" trial F_e {} {}", num(r["trial_F_e"].get<double>()),
                         r.value("outcome", std::string("-")));
    }
    if (r.contains("parent")) {
      role =
          fmt::format(" branch {} of {}", r["branch"].get<int>(), r["parent"].get<std::string>());
    }
    out << fmt::format(
        "  {} seed {:<3} {:<11} attempts {} F_s {} F_f {}{} {}{}\n", r["run_id"].get<std::string>(),
        r["seed"].dump(), r["state"].get<std::string>(), r["attempts"].get<int>(),
        r.contains("F_s") ? num(r["F_s"].get<double>()) : "-",
        r.contains("F_f") ? num(r["F_f"].get<double>()) : "-", role, r["point"].dump(),
        r.contains("error") ? "  error: " + r["error"].get<std::string>().substr(0, 120) : "");
  }
  return 0;
}

}  // namespace wetsweep
