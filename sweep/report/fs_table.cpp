#include "report/fs_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "estimate/threshold_fit.h"
#include "report/threshold_report.h"

namespace wetsweep {
namespace {

using nlohmann::json;

std::string num(const json& v, const char* f = "{:.5g}") {
  return v.is_number() && std::isfinite(v.get<double>()) ? fmt::format(fmt::runtime(f), v.get<double>())
                                                         : "-";
}

std::string other_axes_text(const json& point) {
  json rest = json::object();
  for (const auto& [key, value] : point.items())
    if (key != "model.phi" && key != "model.epsilon" && key != "model.L") rest[key] = value;
  return rest.empty() ? "" : point_axes_text(rest);
}

// How the point's [low, high] was made, in words a physicist would quote it with.
std::string how_text(const json& m, bool has_runs) {
  if (m.empty()) return has_runs ? "no estimate: no run has given a bracket" : "no run done yet";
  if (!m["F_s"].is_number()) return "no estimate: " + m.value("note", std::string("-"));
  const int seeds = m.value("seeds", 0);
  const std::string method = m.value("method", std::string());
  const std::string steps = m.contains("source") ? ", ramp steps" : "";
  if (method == "profile likelihood")
    return fmt::format("profile likelihood over {} seeds{}", seeds, steps);
  if (method == "reference posterior")
    return fmt::format("reference posterior over {} single trials", seeds);
  if (method == kBracketedTMethod)
    return fmt::format("fallback: t over {} seeds' brackets{}", seeds, steps);
  return fmt::format("fallback: bracket hull of {} seed(s){}, NO INTERVAL", seeds, steps);
}

}  // namespace

std::string by_T_text(const json& model) {
  std::string s;
  for (const auto& e : model.value("by_T", json::array())) {
    s += fmt::format("  T {:g}: {}", e["T"].get<double>(),
                     e["F_s"].is_number() ? fmt::format("{} [{}, {}]", num(e["F_s"]),
                                                        num(e["F_s_low"]), num(e["F_s_high"]))
                                          : "-");
  }
  return s;
}

std::string sigma_text(const json& j) {
  if (!j.contains("sigma")) return j.contains("F_s") && j["F_s"].is_number() ? "unresolved" : "-";
  const bool low = j.contains("sigma_low") && j["sigma_low"].is_number() &&
                   j["sigma_low"].get<double>() > 0;
  const bool high = j.contains("sigma_high") && j["sigma_high"].is_number();
  if (low && high) {
    return fmt::format("{} [{}, {}]", num(j["sigma"], "{:.2g}"), num(j["sigma_low"], "{:.2g}"),
                       num(j["sigma_high"], "{:.2g}"));
  }
  if (high) return fmt::format("<= {}", num(j["sigma_high"], "{:.2g}"));
  return "unresolved";
}

std::vector<FsTableRow> fs_table_rows(const json& points_json) {
  std::vector<FsTableRow> rows;
  bool any = false;
  for (const json& p : points_json) {
    FsTableRow r;
    r.point = p["point"];
    r.phi = p["phi"].get<double>();
    r.epsilon = p["epsilon"].get<double>();
    r.L = p["L"].get<double>();
    r.other_axes = other_axes_text(r.point);
    r.model = p.value("threshold_model", json::object());
    const bool has_runs = p.value("n_Fs", 0) > 0;
    any = any || !r.model.empty() || has_runs;
    r.how = how_text(r.model, has_runs);
    r.sigma = sigma_text(r.model);
    r.converged = !r.model.contains("converged_in_T") || r.model.contains("source")
                      ? "-"
                  : r.model["converged_in_T"].get<bool>() ? "yes"
                                                           : "NOT CONVERGED";
    r.eq15 = p.value("Fs_eq15", json());
    const std::string method = r.model.value("method", std::string());
    if (r.model.contains("note") && r.model["F_s"].is_number()) {
      const bool fallback = method == "brackets" || method == kBracketedTMethod;
      r.notes.push_back((fallback ? "why the fallback: " : "") + r.model["note"].get<std::string>());
    }
    if (r.model.contains("T") && r.model.contains("T_max") && r.model["T"].is_number() &&
        r.model["T"].get<double>() < r.model["T_max"].get<double>())
      r.notes.push_back(fmt::format(
          "F_s at T = {:g} tau, the longest T with {}; only extended trials reach "
          "T_max = {:g} tau (F_s(T) below)",
          r.model["T"].get<double>(),
          r.model.value("statistical", false) ? "an interval" : "an estimate",
          r.model["T_max"].get<double>()));
    if (r.model.contains("convergence_note"))
      r.notes.push_back(r.model["convergence_note"].get<std::string>());
    if (r.model.value("within_seed_noise", 0.0) > 0)
      r.notes.push_back(fmt::format("within-seed noise w = {:.2g} (profiled beside sigma)",
                                    r.model["within_seed_noise"].get<double>()));
    rows.push_back(std::move(r));
  }
  if (!any) return {};
  std::stable_sort(rows.begin(), rows.end(), [](const FsTableRow& a, const FsTableRow& b) {
    return std::tie(a.phi, a.epsilon, a.L, a.point) < std::tie(b.phi, b.epsilon, b.L, b.point);
  });
  return rows;
}

void print_fs_table(const std::string& study, const std::vector<FsTableRow>& rows,
                    std::ostream& out) {
  if (rows.empty()) return;
  const bool others = std::any_of(rows.begin(), rows.end(),
                                  [](const FsTableRow& r) { return !r.other_axes.empty(); });
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head = {"phi", "eps", "L"};
  if (others) head.push_back("other axes");
  for (const char* h : {"F_s", "[low, high] 95 %", "how the interval was made", "seeds", "trials",
                        "T (tau)", "sigma over seeds", "converged", "Eq. (15)"})
    head.push_back(h);
  cells.push_back(head);
  for (const FsTableRow& r : rows) {
    const json& m = r.model;
    std::vector<std::string> c = {fmt::format("{:g}", r.phi), fmt::format("{:g}", r.epsilon),
                                  fmt::format("{:g}", r.L)};
    if (others) c.push_back(r.other_axes.empty() ? "-" : r.other_axes);
    const bool est = m.contains("F_s") && m["F_s"].is_number();
    c.push_back(est ? num(m["F_s"]) : "-");
    c.push_back(est ? fmt::format("[{}, {}]", num(m["F_s_low"]), num(m["F_s_high"])) : "-");
    c.push_back(r.how);
    c.push_back(m.contains("seeds") ? std::to_string(m["seeds"].get<int>()) : "-");
    c.push_back(m.contains("trials") ? std::to_string(m["trials"].get<int>()) : "-");
    c.push_back(m.contains("T") ? num(m["T"], "{:g}") : m.contains("source") ? "ramp" : "-");
    c.push_back(r.sigma);
    c.push_back(r.converged);
    c.push_back(num(r.eq15));
    cells.push_back(c);
  }
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& c : cells)
    for (std::size_t k = 0; k < c.size(); ++k) width[k] = std::max(width[k], c[k].size());
  out << fmt::format(
      "study {}: F_s per state point, 95 % intervals (docs/estimating_Fs.md), beside Eq. (15) "
      "with B = 0.45, phi_rcp = 0.84\n",
      study);
  const std::size_t text_column = head.size() - 7;  // "how": left-aligned, the rest right
  for (const auto& c : cells) {
    std::string line = " ";
    for (std::size_t k = 0; k < c.size(); ++k) {
      line += " ";
      line += k == text_column ? fmt::format("{:<{}}", c[k], width[k])
                               : fmt::format("{:>{}}", c[k], width[k]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  }
  for (const FsTableRow& r : rows) {
    const std::string label = fmt::format("phi {:g} eps {:g} L {:g}{}", r.phi, r.epsilon, r.L,
                                          r.other_axes.empty() ? "" : " " + r.other_axes);
    for (const std::string& n : r.notes) out << "  " << label << ": " << n << "\n";
    if (!r.model.contains("by_T") || r.model["by_T"].empty()) continue;
    out << "  " << label << ": F_s(T)" << by_T_text(r.model) << "\n";
  }
  out << "  (per run and mean +- standard error per point: results --runs-table, --json)\n";
}

}  // namespace wetsweep
