// The three forms of `wetsweep results`: the whole view as JSON, the state points as CSV, and
// a table of points, chains and runs beside Eq. (15) for a reader at a terminal.
#include <fmt/format.h>

#include <cmath>

#include "report/eq15.h"
#include "report/results_view.h"
#include "report/threshold_report.h"

namespace wetsweep {
namespace {

using nlohmann::json;

std::string num(double v, const char* f = "{:.5g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : "-";
}

void print_points_table(const ResultsView& v, std::ostream& out) {
  out << fmt::format(
      "study {}: F_s and F_f per state point (mean +- standard error over n runs; - where the "
      "runs cannot give one: one run, or all alike; the threshold model's interval below), "
      "beside Eq. (15) with B = {}, phi_rcp = {}\n",
      v.study, kPaperB, kPaperPhiRcp);
  out << fmt::format("{:>6} {:>8} {:>6} {:>3} {:>10} {:>9} {:>11} {:>10} {:>3} {:>10} {:>9}\n",
                     "phi", "eps", "L", "n", "F_s", "+-", "F_sL/8eps", "Eq.15", "n", "F_f", "+-");
  for (const auto& p : v.points) {
    const wetstore::StatePoint& sp = p.state_point;
    const double eq = eq15_Fs(sp.phi, sp.epsilon, sp.L);
    out << fmt::format(
        "{:>6.3f} {:>8.4g} {:>6.4g} {:>3} {:>10} {:>9} {:>11} {:>10} {:>3} {:>10} {:>9}\n", sp.phi,
        sp.epsilon, sp.L, p.n_Fs, p.n_Fs ? num(p.Fs_mean) : "-",
        p.n_Fs > 1 && p.Fs_se > 0 ? num(p.Fs_se, "{:.2g}") : "-",
        p.n_Fs ? num(p.Fs_mean * sp.L / (8 * sp.epsilon), "{:.3f}") : "-", num(eq), p.n_Ff,
        p.n_Ff ? num(p.Ff_mean) : "-", p.n_Ff > 1 && p.Ff_se > 0 ? num(p.Ff_se, "{:.2g}") : "-");
  }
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
  for (const auto& r : v.runs_json) {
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
        "  {} seed {:<3} {:<11} attempts {} F_s {} F_f {}{} {}{}{}\n",
        r["run_id"].get<std::string>(), r["seed"].dump(), r["state"].get<std::string>(),
        r["attempts"].get<int>(), r.contains("F_s") ? num(r["F_s"].get<double>()) : "-",
        r.contains("F_f") ? num(r["F_f"].get<double>()) : "-", role, r["point"].dump(),
        r.contains("error") ? "  error: " + r["error"].get<std::string>().substr(0, 120) : "",
        r.contains("withheld") ? "  WITHHELD: " + r["withheld"].get<std::string>() : "");
  }
}

}  // namespace

void print_results_json(const ResultsView& v, std::ostream& out) {
  json all = {{"study", v.study}, {"points", v.points_json}, {"runs", v.runs_json}};
  if (!v.withheld.empty()) all["withheld"] = v.withheld;
  if (!v.chains_json.empty()) all["bisection_chains"] = v.chains_json;
  out << all.dump(2) << "\n";
}

void print_results_csv(const ResultsView& v, std::ostream& out) {
  out << "phi,epsilon,L,n_Fs,Fs_mean,Fs_se,Fs_L_over_8eps,Fs_eq15,n_Ff,Ff_mean,Ff_se,"
         "Fs_model,Fs_model_low,Fs_model_high,sigma,sigma_low,sigma_high,seeds,trials,T_max,"
         "converged_in_T,Fs_model_method\n";
  for (const auto& p : v.points_json) {
    auto f = [&](const char* k) { return p.contains(k) && !p[k].is_null() ? p[k].dump() : ""; };
    const nlohmann::json t = p.value("threshold_model", nlohmann::json::object());
    auto g = [&](const char* k) { return t.contains(k) && !t[k].is_null() ? t[k].dump() : ""; };
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                       f("phi"), f("epsilon"), f("L"), f("n_Fs"), f("Fs_mean"), f("Fs_se"),
                       f("Fs_L_over_8eps"), f("Fs_eq15"), f("n_Ff"), f("Ff_mean"), f("Ff_se"),
                       g("F_s"), g("F_s_low"), g("F_s_high"), g("sigma"), g("sigma_low"),
                       g("sigma_high"), g("seeds"), g("trials"), g("T_max"), g("converged_in_T"),
                       g("method"));
  }
}

void print_results_table(const ResultsView& v, std::ostream& out) {
  print_withheld(v.study, v.withheld, out);
  print_points_table(v, out);
  print_threshold_table(v.threshold, out);
  if (!v.chains_json.empty()) print_chains_table(v, out);
  print_runs_table(v, out);
}

}  // namespace wetsweep
