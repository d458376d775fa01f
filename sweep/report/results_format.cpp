// The three forms of `wetsweep results`: the whole view as JSON, the state points as CSV, and
// a table of points, chains and runs beside Eq. (15) for a reader at a terminal.
#include <fmt/format.h>

#include <cmath>
#include <map>

#include "common/run_label.h"
#include "report/build_provenance.h"
#include "report/fs_table.h"
#include "report/results_view.h"
#include "report/threshold_report.h"

namespace wetsweep {
namespace {

using nlohmann::json;

std::string num(double v, const char* f = "{:.5g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : "-";
}

void print_chains_table(const ResultsView& v, std::ostream& out) {
  out << fmt::format(
      "bisection chains ({}): bracket [low, high], arrested at low, fluid at high (trials: a "
      "arrested, f fluid, u undetermined, ? running; +k: extended k times, each doubling the "
      "duration)\n",
      v.chains_json.size());
  for (const auto& c : v.chains_json) {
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
        "  seed {:<3} {:<6} [{}, {}] F_s {} rounds {} trials:{} {}{}{}\n", c["seed"].dump(),
        c["state"].get<std::string>(), num(c["low"].get<double>()), num(c["high"].get<double>()),
        c.contains("F_s") ? num(c["F_s"].get<double>()) : "-", c["rounds"].get<int>(), forces,
        c["point"].dump(), c.contains("note") ? "  note: " + c["note"].get<std::string>() : "",
        c.contains("withheld") ? "  WITHHELD: " + c["withheld"].get<std::string>() : "");
  }
}

void print_runs_table(const ResultsView& v, std::ostream& out) {
  out << fmt::format("runs ({}):\n", v.runs_json.size());
  std::map<std::string, const RunRow*> row_of;
  for (const RunRow& row : v.rows) row_of[row.run.run_id] = &row;
  for (const json& r : v.runs_json) {
    const RunRow& row = *row_of.at(r["run_id"].get<std::string>());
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
        "  {} {:<11} attempts {} {} F_s {} F_f {}{}{}{}\n", run_label(row.run),
        r["state"].get<std::string>(), r["attempts"].get<int>(), row.outcome.value_or("-"),
        r.contains("F_s") ? num(r["F_s"].get<double>()) : "-",
        r.contains("F_f") ? num(r["F_f"].get<double>()) : "-", role,
        r.contains("error") ? "  error: " + r["error"].get<std::string>().substr(0, 120) : "",
        r.contains("withheld") ? "  WITHHELD: " + r["withheld"].get<std::string>() : "");
  }
}

}  // namespace

void print_results_json(const ResultsView& v, std::ostream& out) {
  json all = {{"study", v.study}, {"points", v.points_json}, {"runs", v.runs_json}};
  if (const std::string note = builds_note(v.builds()); !note.empty()) all["builds"] = note;
  if (!v.withheld.empty()) all["withheld"] = v.withheld;
  if (!v.chains_json.empty()) all["bisection_chains"] = v.chains_json;
  out << all.dump(2) << "\n";
}

// A CSV cell of a JSON value: numbers with the twelve digits they carry (run_rows.cpp), text
// as it is, "" for none.
std::string csv_cell(const json& obj, const char* key) {
  if (!obj.contains(key) || obj[key].is_null()) return "";
  const json& v = obj[key];
  if (v.is_number_float()) return fmt::format("{:.12g}", v.get<double>());
  return v.is_string() ? v.get<std::string>() : v.dump();
}

void print_results_csv(const ResultsView& v, std::ostream& out) {
  out << "phi,epsilon,L,n_Fs,Fs_mean,Fs_se,Fs_L_over_8eps,Fs_eq15,n_Ff,Ff_mean,Ff_se,"
         "Fs_model,Fs_model_low,Fs_model_high,sigma,sigma_low,sigma_high,seeds,trials,T_max,"
         "converged_in_T,Fs_model_method,n_arrested,n_fluid,n_undetermined,dvy_mean,dvy_se,"
         "arrest_time_median,Ff_model,Ff_model_low,Ff_model_high,Ff_model_method,Ff_packings\n";
  for (const auto& p : v.points_json) {
    auto f = [&](const char* k) { return csv_cell(p, k); };
    const json t = p.value("threshold_model", json::object());
    auto g = [&](const char* k) { return csv_cell(t, k); };
    const json x = p.value("fixed_force", json::object());
    auto h = [&](const char* k) { return csv_cell(x, k); };
    const json m = p.value("fluidization_model", json::object());
    auto ff = [&](const char* k) { return csv_cell(m, k); };
    out << fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},"
        "{},{},{},{},{}\n",
        f("phi"), f("epsilon"), f("L"), f("n_Fs"), f("Fs_mean"), f("Fs_se"), f("Fs_L_over_8eps"),
        f("Fs_eq15"), f("n_Ff"), f("Ff_mean"), f("Ff_se"), g("F_s"), g("F_s_low"), g("F_s_high"),
        g("sigma"), g("sigma_low"), g("sigma_high"), g("seeds"), g("trials"), g("T_max"),
        g("converged_in_T"), g("method"), h("arrested"), h("fluid"), h("undetermined"),
        h("dvy_mean"), h("dvy_se"), h("arrest_time_median"), ff("F_f"), ff("F_f_low"),
        ff("F_f_high"), ff("method"), ff("seeds"));
  }
}

void print_run_rows(const ResultsView& v, bool as_json, std::ostream& out,
                    const wetstore::Store* store) {
  if (as_json) {
    out << runs_table_json(v.rows, store).dump(2) << "\n";
  } else {
    print_runs_csv(v.rows, out);
  }
}

// Per point, the runs that end at one force: how many arrested, flowed or could not tell.
static void print_fixed_force_table(const ResultsView& v, std::ostream& out) {
  out << "fixed-force runs per point: arrested / fluid / undetermined, <Delta v_y> +- standard "
         "error over the runs (- for one run), median arrest time of the arrested (tau)\n";
  for (const auto& p : v.points) {
    const auto f = v.fixed_force.find(p.point_json);
    if (f == v.fixed_force.end()) continue;
    const json& x = f->second;
    std::string forces;
    for (const auto& F : x["F_e"]) forces += (forces.empty() ? "" : ", ") + num(F.get<double>());
    out << fmt::format("  phi {} eps {} L {} at F_e {}: {} / {} / {}, <Delta v_y> {} +- {}, "
                       "median arrest time {}\n",
                       p.state_point.phi, p.state_point.epsilon, p.state_point.L, forces,
                       x["arrested"].get<int>(), x["fluid"].get<int>(), x["undetermined"].get<int>(),
                       x["dvy_mean"].is_null() ? "-" : num(x["dvy_mean"].get<double>(), "{:.3g}"),
                       x["dvy_se"].is_null() ? "-" : num(x["dvy_se"].get<double>(), "{:.2g}"),
                       x["arrest_time_median"].is_null()
                           ? "-"
                           : num(x["arrest_time_median"].get<double>(), "{:.4g}"));
  }
}

namespace {

// F_f - F_s per point, where its runs measure both (their "hysteresis" member).
void print_hysteresis_table(const ResultsView& v, std::ostream& out) {
  bool header = false;
  for (const auto& p : v.points_json) {
    if (!p.contains("hysteresis")) continue;
    const auto& h = p["hysteresis"];
    if (!header) {
      out << "hysteresis F_f - F_s per point (each run's own difference; 95 % interval by "
             "Student's t over the runs)\n";
      header = true;
    }
    out << fmt::format("  phi {:g} eps {:g} L {:g}: {:.5g} {} over {} run(s)\n", p["phi"].get<double>(),
                       p["epsilon"].get<double>(), p["L"].get<double>(), h["width"].get<double>(),
                       h["low"].is_number() ? fmt::format("[{:.5g}, {:.5g}]", h["low"].get<double>(),
                                                          h["high"].get<double>())
                                            : "(" + h["interval"].get<std::string>() + ")",
                       h["n"].get<int>());
  }
}

// F_f per point by the threshold model over the ramps' F_f brackets (fluidization.h).
void print_fluidization_table(const ResultsView& v, std::ostream& out) {
  bool header = false;
  for (const auto& p : v.points_json) {
    if (!p.contains("fluidization_model")) continue;
    const json& m = p["fluidization_model"];
    if (!header) {
      out << "F_f by the threshold model over the ramps' F_f brackets (95 % interval; a "
             "packing's branches are one seed; docs/estimating_Fs.md)\n";
      header = true;
    }
    const std::string interval =
        m["F_f"].is_number() ? fmt::format("[{}, {}]", num(m["F_f_low"].get<double>()),
                                           num(m["F_f_high"].get<double>()))
                             : "-";
    std::string mark = fallback_mark(m);
    if (m.value("within_seed_noise", 0.0) > 0)
      mark += fmt::format("within-packing noise w = {:.2g} (branches disagree)",
                          m["within_seed_noise"].get<double>());
    out << fmt::format("  phi {:g} eps {:g} L {:g}: F_f {} {} sigma {} from {} packing(s), {} "
                       "bracket(s)  {}\n",
                       p["phi"].get<double>(), p["epsilon"].get<double>(), p["L"].get<double>(),
                       m["F_f"].is_number() ? num(m["F_f"].get<double>()) : "-", interval,
                       m.contains("sigma") ? num(m["sigma"].get<double>(), "{:.2g}") : "-",
                       m["seeds"].get<int>(), m["trials"].get<int>() / 2, mark);
  }
}

}  // namespace

void print_results_table(const ResultsView& v, std::ostream& out) {
  print_withheld(v.study, v.withheld, out);
  // One F_s table (fs_table.h); a study of fixed forces has none, and its table is the
  // outcomes'.
  print_fs_table(v.study, fs_table_rows(v.points_json), out);
  if (const std::string note = builds_note(v.builds()); !note.empty())
    out << "note: " << note << "\n";
  if (!v.fixed_force.empty()) print_fixed_force_table(v, out);
  print_fluidization_table(v, out);
  print_hysteresis_table(v, out);
  if (!v.chains_json.empty()) print_chains_table(v, out);
  print_runs_table(v, out);
}

}  // namespace wetsweep
