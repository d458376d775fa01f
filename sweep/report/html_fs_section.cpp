#include "report/html_fs_section.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "report/fs_table.h"
#include "report/html.h"

namespace wetsweep {
namespace {

using html::escape;
using html::number_cell;
using nlohmann::json;

// A table whose columns are dropped where no row has anything in them (every cell "-").
struct Table {
  struct Column {
    std::string head;
    bool text = false;
  };
  std::vector<Column> columns;
  std::vector<std::string> row_attrs;
  std::vector<std::vector<std::pair<std::string, bool>>> rows;  // cell html, filled

  void add(const std::string& attrs) {
    row_attrs.push_back(attrs);
    rows.emplace_back();
  }
  void number(const json& obj, const char* key, const char* shown = "{:.5g}") {
    const bool filled = obj.is_object() && obj.contains(key) && obj[key].is_number();
    rows.back().emplace_back(number_cell(obj, key, shown), filled);
  }
  void text(const std::string& s) {
    rows.back().emplace_back("<td class=\"text\">" + escape(s.empty() ? "-" : s) + "</td>",
                             !s.empty() && s != "-");
  }
  std::string render(const std::string& id) const {
    std::vector<bool> keep(columns.size(), false);
    for (const auto& r : rows)
      for (std::size_t k = 0; k < r.size() && k < keep.size(); ++k) keep[k] = keep[k] || r[k].second;
    std::string s = "<table id=\"" + id + "\"><tr>";
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (keep[k]) s += (columns[k].text ? "<th class=\"text\">" : "<th>") + columns[k].head + "</th>";
    s += "</tr>\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      s += "<tr" + row_attrs[i] + ">";
      for (std::size_t k = 0; k < rows[i].size(); ++k)
        if (keep[k]) s += rows[i][k].first;
      s += "</tr>\n";
    }
    return s + "</table>\n";
  }
};

std::string point_label(const FsTableRow& r) {
  return fmt::format("&phi; {:g}, &epsilon; {:g}, L {:g}{}", r.phi, r.epsilon, r.L,
                     r.other_axes.empty() ? "" : ", " + escape(r.other_axes));
}

// One point's bisection chains as bracket ladders: each chain's trials in the order they ran,
// at their force; filled: arrested, open: fluid, grey: no verdict yet.
std::string ladders_svg(const std::vector<const json*>& chains) {
  double lo = INFINITY, hi = -INFINITY;
  std::size_t longest = 1;
  for (const json* c : chains) {
    longest = std::max(longest, (*c)["trials"].size());
    for (const json& t : (*c)["trials"]) {
      lo = std::min(lo, t["F_e"].get<double>());
      hi = std::max(hi, t["F_e"].get<double>());
    }
  }
  if (!(hi > lo)) hi = lo + 1e-9;
  const double W = 560, H = 220, left = 70, right = 110, top = 10, bottom = 30;
  const auto X = [&](std::size_t i) { return left + (W - left - right) * (i + 0.5) / longest; };
  const auto Y = [&](double F) { return top + (H - top - bottom) * (hi - F) / (hi - lo); };
  static const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                   "#8c564b", "#e377c2", "#17becf"};
  std::string s = fmt::format(
      "<svg class=\"ladder\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
      "role=\"img\"><rect x=\"{2}\" y=\"{3}\" width=\"{4}\" height=\"{5}\" fill=\"none\" "
      "stroke=\"#999\"/>",
      W, H, left, top, W - left - right, H - top - bottom);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" text-anchor=\"end\">{:.5g}</text>",
                   left - 4, top + 10, hi);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" text-anchor=\"end\">{:.5g}</text>",
                   left - 4, H - bottom, lo);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" text-anchor=\"end\">F_e</text>",
                   left - 4, 0.5 * H);
  s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">trial of "
                   "the chain, in the order run</text>",
                   0.5 * (left + W - right), H - 8);
  for (std::size_t k = 0; k < chains.size(); ++k) {
    const json& c = *chains[k];
    const char* colour = kColours[k % 8];
    std::string line;
    std::size_t i = 0;
    std::string marks;
    for (const json& t : c["trials"]) {
      // Each chain a few pixels beside the others, so that chains at the same forces all show.
      const double x = X(i++) + 6.0 * (k - 0.5 * (chains.size() - 1.0)),
                   y = Y(t["F_e"].get<double>());
      line += fmt::format("{:.1f},{:.1f} ", x, y);
      const std::string o = t["outcome"].get<std::string>();
      const std::string fill = o == "arrested" ? colour : o == "fluid" ? "white" : "#bbb";
      marks += fmt::format(
          "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\" stroke=\"{}\"><title>seed {} "
          "F_e {:.6g}: {}</title></circle>",
          x, y, fill, colour, c["seed"].dump(), t["F_e"].get<double>(), escape(o));
    }
    s += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1\"/>",
                     line, colour);
    s += marks;
    s += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"{}\">seed {} {}</text>",
                     W - right + 8, top + 12 + 13 * k, colour, c["seed"].dump(),
                     escape(c["state"].get<std::string>()));
  }
  return s + "</svg>\n";
}

std::string point_details(const FsTableRow& r, const ResultsView& v) {
  std::vector<const json*> chains;
  for (const json& c : v.chains_json)
    if (c["point"] == r.point) chains.push_back(&c);
  const bool by_t = r.model.contains("by_T") && !r.model["by_T"].empty();
  if (r.notes.empty() && chains.empty() && !by_t) return "";
  std::string s = "<h3>" + point_label(r) + "</h3>\n";
  if (!r.notes.empty()) {
    s += "<ul class=\"note\">";
    for (const std::string& n : r.notes) s += "<li>" + escape(n) + "</li>";
    s += "</ul>\n";
  }
  if (!chains.empty()) {
    s += fmt::format("<p>{} bisection chain(s): filled arrested, open fluid, grey no verdict "
                     "yet.</p>\n",
                     chains.size());
    s += ladders_svg(chains);
  }
  if (by_t) {
    Table t;
    t.columns = {{"T (&tau;)"}, {"F_s"}, {"low"}, {"high"}, {"how", true}};
    for (const json& e : r.model["by_T"]) {
      t.add("");
      t.number(e, "T", "{:g}");
      t.number(e, "F_s");
      t.number(e, "F_s_low");
      t.number(e, "F_s_high");
      t.text(e.value("method", std::string()));
    }
    s += "<p>F_s(T): the estimate from the verdicts at T, up to the longest trial.</p>\n" +
         t.render("by_T");
  }
  return s;
}

std::string fluidization_html(const ResultsView& v) {
  Table t;
  t.columns = {{"&phi;"}, {"&epsilon;"}, {"L"}, {"F_f"}, {"low"}, {"high"},
               {"interval", true}, {"packings"}};
  for (const json& p : v.points_json) {
    if (!p.contains("fluidization_model")) continue;
    const json& m = p["fluidization_model"];
    t.add(fmt::format(" data-point=\"{}\"", escape(p["point"].dump())));
    for (const char* k : {"phi", "epsilon", "L"}) t.number(p, k, "{:g}");
    for (const char* k : {"F_f", "F_f_low", "F_f_high"}) t.number(m, k);
    t.text(m.value("method", std::string()));
    t.number(m, "seeds", "{:g}");
  }
  if (t.rows.empty()) return "";
  return "<h3>F_f by the threshold model over the ramps' F_f brackets</h3>\n" +
         t.render("fluidization");
}

}  // namespace

std::string fs_section_html(const ResultsView& v) {
  const std::vector<FsTableRow> rows = fs_table_rows(v.points_json);
  std::string s;
  if (!rows.empty()) {
    s += "<p class=\"note\">F_s per state point with its 95 % interval and how the interval was "
         "made (the threshold model over the seeds, or a fallback, named); Eq. (15) with "
         "B = 0.45, &phi;<sub>rcp</sub> = 0.84. Per run and mean &plusmn; standard error per "
         "point: <code>results --runs-table</code>, <code>--json</code>.</p>\n";
    Table t;
    t.columns = {{"&phi;"},      {"&epsilon;"},          {"L"},       {"other axes", true},
                 {"F_s"},        {"low"},                {"high"},    {"how the interval was made", true},
                 {"seeds"},      {"trials"},             {"T (&tau;)"},
                 {"&sigma; over seeds", true},           {"converged in T", true},
                 {"Eq. (15)"}};
    for (const FsTableRow& r : rows) {
      const json axes = {{"phi", r.phi}, {"epsilon", r.epsilon}, {"L", r.L}};
      t.add(fmt::format(" data-point=\"{}\"", escape(r.point.dump())));
      for (const char* k : {"phi", "epsilon", "L"}) t.number(axes, k, "{:g}");
      t.text(r.other_axes);
      for (const char* k : {"F_s", "F_s_low", "F_s_high"}) t.number(r.model, k);
      t.text(r.how);
      t.number(r.model, "seeds", "{:g}");
      t.number(r.model, "trials", "{:g}");
      t.number(r.model, "T", "{:g}");
      t.text(r.sigma);
      t.text(r.converged);
      t.number(json{{"Fs_eq15", r.eq15}}, "Fs_eq15");
    }
    s += t.render("points");
    for (const FsTableRow& r : rows) s += point_details(r, v);
  }
  return s + fluidization_html(v);
}

}  // namespace wetsweep
