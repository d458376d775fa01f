#include "report/html_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/run_label.h"
#include "common/store_access.h"
#include "contract/run_folder_files.h"
#include "driver/progress_view.h"
#include "report/build_provenance.h"
#include "report/html.h"
#include "report/html_fs_section.h"
#include "report/reports.h"
#include "report/results_view.h"
#include "report/study_eta.h"
#include "report/verified_points.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using html::escape;
using html::number_cell;
using html::text_cell;
using nlohmann::json;

// A description is a sentence of its own; the page's sentence goes on after it.
std::string without_final_stop(std::string s) {
  while (!s.empty() && (s.back() == '.' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string now_utc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

std::string progress_section(const wetstore::Store& store, std::int64_t id, const fs::path& root,
                             int workers) {
  const auto c = store.counts(id);
  std::string s = "<h2 id=\"progress\">Progress</h2>\n<table><tr>";
  for (const auto& [state, n] : c) s += "<th>" + escape(wetstore::to_string(state)) + "</th>";
  s += "</tr><tr>";
  for (const auto& [state, n] : c)
    s += fmt::format("<td data-key=\"{}\" data-value=\"{}\">{}</td>", wetstore::to_string(state), n, n);
  s += "</tr></table>\n<p>" + escape(study_eta(store, id, root, workers)) + "</p>\n";
  return s;
}

// The point's axes other than the state point (a force, a trial length): what tells two rows
// of one phi, eps, L apart.
std::string other_axes(const json& point) {
  std::string s;
  for (const auto& [key, value] : point.items()) {
    if (key == "model.phi" || key == "model.epsilon" || key == "model.L") continue;
    s += (s.empty() ? "" : ", ") + key.substr(key.rfind('.') + 1) + " " + value.dump();
  }
  return s;
}

std::string fixed_force_section(const ResultsView& v) {
  std::string s =
      "<h3>Runs at one fixed force</h3>\n<table id=\"fixed_force\"><tr><th>&phi;</th>"
      "<th>&epsilon;</th><th>L</th><th class=\"text\">other axes</th><th>arrested</th>"
      "<th>fluid</th><th>undetermined</th><th>&lt;&Delta;v_y&gt;</th><th>&plusmn;</th>"
      "<th>median arrest time (&tau;)</th></tr>\n";
  for (const json& p : v.points_json) {
    if (!p.contains("fixed_force")) continue;
    const json& f = p["fixed_force"];
    s += fmt::format("<tr data-point=\"{}\">", escape(p["point"].dump()));
    for (const char* k : {"phi", "epsilon", "L"}) s += number_cell(p, k);
    s += "<td class=\"text\">" + escape(other_axes(p["point"])) + "</td>";
    for (const char* k : {"arrested", "fluid", "undetermined", "dvy_mean", "dvy_se",
                          "arrest_time_median"})
      s += number_cell(f, k);
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

std::string points_section(const ResultsView& v) {
  std::string s = "<h2 id=\"results\">Results per state point</h2>\n" + fs_section_html(v);
  return v.fixed_force.empty() ? s : s + fixed_force_section(v);
}

// The figures `plot` drew into `dir`, each PNG shown with links to its SVG and CSV.
std::string figures_section(const fs::path& dir, const fs::path& out_dir, int* images) {
  std::vector<fs::path> pngs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".png") pngs.push_back(e.path());
  std::sort(pngs.begin(), pngs.end());
  std::string s = "<h2 id=\"figures\">Figures</h2>\n<p class=\"note\" id=\"figures-shown\"></p>\n";
  if (pngs.empty()) s += "<p>No figure: no finished run to draw.</p>\n";
  for (const fs::path& png : pngs) {
    const std::string rel = fs::proximate(png, out_dir).string();
    std::string links;
    for (const char* ext : {".svg", ".csv"}) {
      fs::path other = png;
      other.replace_extension(ext);
      if (fs::exists(other))
        links += fmt::format(" <a href=\"{}\">{}</a>", escape(fs::proximate(other, out_dir).string()),
                             ext + 1);
    }
    s += fmt::format("<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}{}</figcaption></figure>\n",
                     escape(rel), escape(png.stem().string()), escape(png.stem().string()), links);
    ++*images;
  }
  return s;
}

std::string runs_section(const ResultsView& v, const fs::path& root, const fs::path& out_dir) {
  std::string s = fmt::format(
      "<h2 id=\"runs\">Runs ({})</h2>\n<table id=\"runs_table\"><tr><th class=\"text\">run</th>"
      "<th class=\"text\">id</th><th class=\"text\">state</th><th class=\"text\">outcome</th>"
      "<th>F_e</th><th>&lt;&Delta;v_y&gt;</th><th>arrest time</th><th>F_s</th><th>F_f</th>"
      "<th>attempts</th><th>wall s</th><th class=\"text\">build</th><th class=\"text\">log</th>"
      "</tr>\n",
      v.rows.size());
  for (const RunRow& r : v.rows) {
    const json n = {{"F_e", r.F_e ? json(*r.F_e) : json()},
                    {"dvy", r.dvy ? json(*r.dvy) : json()},
                    {"arrest_time", r.arrest_time ? json(*r.arrest_time) : json()},
                    {"F_s", r.F_s ? json(r.F_s->estimate) : json()},
                    {"F_f", r.F_f ? json(r.F_f->estimate) : json()},
                    {"attempts", r.run.attempts},
                    {"wall_seconds", r.run.wall_seconds}};
    const fs::path log = root / r.run.run_id / wetcontract::kWorkerLog;
    s += fmt::format("<tr data-run=\"{}\"{}>", r.run.run_id,
                     r.withheld.empty() ? "" : " class=\"withheld\"");
    // The label without the id's first digits: the next column holds the whole id.
    std::string label = run_label(r.run);
    const std::string short_id = " (" + r.run.run_id.substr(0, 8) + ")";
    if (const auto at = label.find(short_id); at != std::string::npos) label.erase(at, short_id.size());
    s += "<td class=\"text\">" + escape(label) + "</td>";
    s += "<td class=\"text\"><code>" + r.run.run_id + "</code></td>";
    s += "<td class=\"text\">" + escape(wetstore::to_string(r.run.state)) + "</td>";
    s += "<td class=\"text\">" +
         escape(r.withheld.empty() ? r.outcome.value_or("-") : "withheld") + "</td>";
    for (const char* k : {"F_e", "dvy", "arrest_time", "F_s", "F_f", "attempts"})
      s += number_cell(n, k);
    s += number_cell(n, "wall_seconds", "{:.1f}");
    // The commit and kernel in the cell, the whole record (compiler, flags, host) on hover.
    s += fmt::format("<td class=\"text\" title=\"{}\">{}</td>",
                     escape(r.build ? r.build->describe() : "not recorded"),
                     escape(build_cell(r.build)));
    s += fs::exists(log) ? fmt::format("<td class=\"text\"><a href=\"{}\">worker.log</a></td>",
                                       escape(fs::proximate(log, out_dir).string()))
                         : "<td class=\"text\">-</td>";
    s += "</tr>\n";
  }
  s += "</table>\n";
  if (const std::string note = builds_note(v.builds()); !note.empty())
    s += "<p id=\"builds\" class=\"note\">Note: " + escape(note) + "</p>\n";
  if (!v.withheld.empty()) {
    s += "<h3 class=\"withheld\">Withheld runs: their files do not verify</h3>\n<ul id=\"withheld\">";
    for (const auto& [id, why] : v.withheld)
      s += fmt::format("<li><code>{}</code>: {}</li>", id, escape(why));
    s += "</ul>\n";
  }
  return s;
}

std::string reproduce_section(const std::string& db, const std::string& name,
                              const std::string& definition_file) {
  const std::string s = "wetsweep --db " + db;
  return "<h2 id=\"reproduce\">To reproduce</h2>\n<pre>" +
         escape(fmt::format("{} launch {}      # the definition above, as the store keeps it\n"
                            "{} status '{}'\n{} results '{}' --json\n{} plot '{}' --out figures\n"
                            "{} report '{}' --out report\n",
                            s, definition_file, s, name, s, name, s, name, s, name)) +
         "</pre>\n";
}

// Counts the figures the browser could show: a page says plainly when one is missing.
constexpr const char* kFigureCheck = R"js(<script>
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('figure img'), shown = 0;
  imgs.forEach(function (i) { if (i.complete && i.naturalWidth > 0) shown++; });
  var status = document.getElementById('figures-shown');
  if (status) status.textContent = shown + ' of ' + imgs.length + ' figures shown';
});
</script>)js";

std::string page(const std::string& title, const std::string& body) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{}</title>"
      "<style>{}</style></head>\n<body>\n{}{}\n</body></html>\n",
      escape(title), html::kStyle, body, kFigureCheck);
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) throw wetstore::StoreError(fmt::format("{}: cannot write: {}", path.string(),
                                                 std::strerror(errno)));
}

}  // namespace

int write_reports(const ReportOptions& opt, std::ostream& out) {
  auto store = open_existing(opt.db);
  std::vector<std::string> names = opt.studies;
  if (opt.all) names = studies_or_throw(*store, std::nullopt);
  for (const std::string& n : names) study_or_throw(*store, n);
  const fs::path out_dir = fs::absolute(opt.out_dir);
  fs::create_directories(out_dir);
  const fs::path root = store->runs_folder();
  int rc = 0;
  std::string index_rows;
  for (const std::string& name : names) {
    const std::int64_t id = study_or_throw(*store, name);
    const std::string stem = file_stem(name);
    const fs::path figures = out_dir / (stem + "_figures");
    std::ostringstream drawn;  // the figure files plot names: the page lists them instead
    plot_figures(opt.db, {name}, figures.string(), opt.figure_script, opt.wetsim, drawn);
    const ResultsView v = gather_results(*store, id, name, reported_points(*store, id, opt.wetsim));
    const std::string definition = store->study_definition(name);
    const fs::path definition_file = out_dir / (stem + ".study.json");
    // The store's text of the definition; a damaged one is shown as it is, not parsed.
    const json def = json::parse(definition, nullptr, false);
    const std::string shown = def.is_discarded() ? definition : def.dump(2);
    write_file(definition_file, shown + "\n");
    int images = 0;
    std::string body = fmt::format(
        "<h1>Study {}</h1>\n<p>measurement <b>{}</b>{}; store <code>{}</code>, run folders "
        "<code>{}</code>; written {}.</p>\n",
        escape(name), escape((def.is_object() ? def.value("measurement", "?") : "?")),
        def.is_object() && def.contains("description") && def["description"].is_string() ? " &mdash; " + escape(without_final_stop(def["description"].get<std::string>())) : "",
        escape(store->path()), escape(root.string()), now_utc());
    if (!v.withheld.empty())
      body += fmt::format("<p class=\"withheld\">{} run(s) withheld: their files do not verify "
                          "(listed under Runs); the results leave them out.</p>\n",
                          v.withheld.size());
    body += progress_section(*store, id, root, opt.workers);
    body += points_section(v);
    body += figures_section(figures, out_dir, &images);
    body += runs_section(v, root, out_dir);
    body += "<h2 id=\"definition\">Definition</h2>\n<pre>" + escape(shown) +
            "</pre>\n";
    body += reproduce_section(opt.db, name, definition_file.filename().string());
    const fs::path page_file = out_dir / (stem + ".html");
    write_file(page_file, page("Study " + name, body));
    out << page_file.string() << "\n";
    if (!v.withheld.empty()) rc = 1;
    const auto c = store->counts(id);
    index_rows += fmt::format("<tr><td class=\"text\"><a href=\"{}\">{}</a></td><td class=\"text\">{}"
                              "</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                              escape(page_file.filename().string()), escape(name),
                              escape((def.is_object() ? def.value("measurement", "?") : "?")), v.rows.size(),
                              c.at(wetstore::RunState::kDone), c.at(wetstore::RunState::kFailed));
  }
  if (opt.all) {
    const fs::path index = out_dir / "index.html";
    write_file(index, page("Studies of " + store->path(),
                           fmt::format("<h1>Studies of <code>{}</code></h1>\n<p>written {}.</p>\n"
                                       "<table id=\"studies\"><tr><th class=\"text\">study</th>"
                                       "<th class=\"text\">measurement</th><th>runs</th>"
                                       "<th>done</th><th>failed</th></tr>\n{}</table>\n",
                                       escape(store->path()), now_utc(), index_rows)));
    out << index.string() << "\n";
  }
  return rc;
}

}  // namespace wetsweep
