// `wetsweep report`: a self-contained HTML page per study, checked in a real browser. Headless
// Chromium (Debian's package) renders the page to a PNG and to its DOM; the tables' values (the
// data-value of every cell, all digits) must be those of `results --json`, every figure must
// load, every run must be listed with its log, and nothing may be fetched from elsewhere. A run
// whose files stop verifying is withheld on the page, with why.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "shell.h"
#include "temp_dir.h"
#include "tiny_study.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

const std::string kSweep = WETSWEEP_EXE;

using wetsim::testing::read_file;

std::string unescape(std::string s) {
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"&quot;", "\""}, {"&#39;", "'"}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}}) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + 1))
      s.replace(at, from.size(), to);
  }
  return s;
}

// The DOM as Chromium has it after loading the page and running its script.
std::string rendered_dom(const std::string& page, const std::string& png) {
  const std::string chromium = "chromium --headless --no-sandbox --disable-gpu 2>/dev/null ";
  const Outcome shot =
      sh(chromium + "--window-size=1280,3000 --screenshot=" + png + " file://" + page);
  EXPECT_EQ(shot.rc, 0) << "chromium missing? (scripts/setup.sh installs it)\n" << shot.output;
  const Outcome dom = sh(chromium + "--virtual-time-budget=5000 --dump-dom file://" + page);
  EXPECT_EQ(dom.rc, 0) << dom.output;
  return dom.output;
}

// Each <tr data-point="..."> of the table `id`: its cells' data-value by data-key.
std::map<std::string, std::map<std::string, std::string>> table_rows(const std::string& dom,
                                                                     const std::string& id) {
  std::map<std::string, std::map<std::string, std::string>> rows;
  const auto start = dom.find("id=\"" + id + "\"");
  if (start == std::string::npos) return rows;
  const std::string table = dom.substr(start, dom.find("</table>", start) - start);
  const std::regex row(R"re(<tr data-point="([^"]*)">(.*?)</tr>)re");
  const std::regex cell(R"re(data-key="([^"]+)" data-value="([^"]+)")re");
  for (auto r = std::sregex_iterator(table.begin(), table.end(), row); r != std::sregex_iterator();
       ++r) {
    const std::string cells = (*r)[2];
    auto& values = rows[unescape((*r)[1])];
    for (auto c = std::sregex_iterator(cells.begin(), cells.end(), cell);
         c != std::sregex_iterator(); ++c)
      values[(*c)[1]] = (*c)[2];
  }
  return rows;
}

TEST(HtmlReport, PageInChromiumHoldsTheResultsAndEveryFigure) {
  const std::string dir = wetsim::testing::fresh_test_dir("report_test", "page");
  // Two phi, two seeds, a ramp down through F_s at L = 12 (124 to 132 disks, under a second).
  const json study = {
      {"name", "tiny"},
      {"measurement", "F_s"},
      {"base",
       {{"model", {{"L", 12}}},
        {"preparation", {{"inflation_time", 5}}},
        {"forcing",
         {{"schedule", "ramp"}, {"start", 0.016}, {"stop", 0.001}, {"step", 0.005}, {"hold", 30},
          {"initial_hold", 10}}}}},
      {"axes", {{"model.phi", {0.68, 0.72}}, {"preparation.seed", {1, 2}}}}};
  std::ofstream(dir + "/tiny.json") << study.dump(2);
  const std::string s = kSweep + " --db " + dir + "/store/w.sqlite --jobs 2 ";
  ASSERT_EQ(sh(s + "launch " + dir + "/tiny.json").rc, 0);
  const Outcome rep = sh(s + "report --all --out " + dir + "/report");
  ASSERT_EQ(rep.rc, 0) << rep.output;
  const std::string page = dir + "/report/tiny.html";
  ASSERT_TRUE(fs::exists(page)) << rep.output;
  ASSERT_TRUE(fs::exists(dir + "/report/index.html")) << rep.output;

  // Self-contained: no address outside the folder, no script or style fetched.
  const std::string text = read_file(page);
  EXPECT_EQ(text.find("http://"), std::string::npos);
  EXPECT_EQ(text.find("https://"), std::string::npos);
  EXPECT_EQ(text.find("<link"), std::string::npos);
  EXPECT_EQ(text.find("<script src"), std::string::npos);
  // "To reproduce" follows the definition it points to.
  const std::size_t definition = text.find("id=\"definition\""),
                    reproduce = text.find("id=\"reproduce\"");
  ASSERT_NE(definition, std::string::npos);
  ASSERT_NE(reproduce, std::string::npos);
  EXPECT_LT(definition, reproduce);
  EXPECT_NE(text.find("# the definition above, as the store keeps it"), std::string::npos);

  const std::string dom = rendered_dom(page, dir + "/page.png");
  EXPECT_GT(fs::file_size(dir + "/page.png"), 20000u);
  int images = 0;
  for (auto at = dom.find("<img "); at != std::string::npos; at = dom.find("<img ", at + 1)) ++images;
  EXPECT_GT(images, 2);
  EXPECT_NE(dom.find(std::to_string(images) + " of " + std::to_string(images) + " figures shown"),
            std::string::npos)
      << "not every figure loaded";

  const Outcome results = sh(s + "results tiny --json");
  ASSERT_EQ(results.rc, 0) << results.output;
  const json r = json::parse(results.output);
  const auto rows = table_rows(dom, "points");
  ASSERT_EQ(rows.size(), r["points"].size());
  int compared = 0;
  for (const json& p : r["points"]) {
    const auto& cells = rows.at(p["point"].dump());
    // One F_s table (as results prints it): the mean +- se per point is not in it.
    for (const char* key : {"Fs_mean", "Fs_se", "n_Fs"}) EXPECT_EQ(cells.count(key), 0u) << key;
    for (const char* key : {"phi", "epsilon", "L", "Fs_eq15"}) {
      if (p[key].is_null()) {
        EXPECT_EQ(cells.count(key), 0u) << key;
        continue;
      }
      EXPECT_EQ(json::parse(cells.at(key)), p[key]) << key;  // every digit
      ++compared;
    }
    const json& t = p["threshold_model"];
    for (const char* key : {"F_s", "F_s_low", "F_s_high", "seeds", "trials"}) {
      EXPECT_EQ(json::parse(cells.at(key)), t[key]) << key;
      ++compared;
    }
  }
  EXPECT_GE(compared, 18);
  // Columns that no point fills are left out: a ramp study has no other axes and no T.
  EXPECT_EQ(dom.find("other axes"), std::string::npos);
  EXPECT_EQ(dom.find("T (&tau;)"), std::string::npos);
  EXPECT_EQ(dom.find("T (τ)"), std::string::npos);
  EXPECT_NE(dom.find("how the interval was made"), std::string::npos);
  // A run's short id is not printed beside its whole id.
  for (const json& run : r["runs"]) {
    const std::string id = run["run_id"];
    EXPECT_EQ(dom.find("(" + id.substr(0, 8) + ")"), std::string::npos) << id;
  }
  // The CSV prints the digits a value carries: F_s = 0.0035000000000000005 in JSON (the midpoint
  // of 0.001 and 0.006 in doubles) is 0.0035 there.
  ASSERT_EQ(r["points"][0]["Fs_mean"].dump(), "0.0035000000000000005");
  const Outcome csv = sh(s + "results tiny --csv");
  EXPECT_NE(csv.output.find(",0.0035,"), std::string::npos) << csv.output;
  EXPECT_EQ(csv.output.find("00000000"), std::string::npos) << csv.output;
  // Every run, with its id, and a link to its worker.log that exists.
  for (const json& run : r["runs"]) {
    const std::string id = run["run_id"];
    EXPECT_NE(dom.find("data-run=\"" + id + "\""), std::string::npos) << id;
    EXPECT_TRUE(fs::exists(dir + "/store/w.sqlite.runs/" + id + "/worker.log")) << id;
  }
  EXPECT_NE(text.find("href=\"../store/w.sqlite.runs/"), std::string::npos);
  EXPECT_NE(dom.find("seed 2"), std::string::npos);
  EXPECT_NE(read_file(dir + "/report/index.html").find("href=\"tiny.html\""), std::string::npos);

  // A damaged result.json: its run is withheld, on the page and in the exit status.
  const std::string victim = r["runs"][0]["run_id"];
  std::string result = read_file(dir + "/store/w.sqlite.runs/" + victim + "/result.json");
  result.replace(result.find("\"n_disks\": 1"), 12, "\"n_disks\": 9");  // 124 -> 924
  std::ofstream(dir + "/store/w.sqlite.runs/" + victim + "/result.json") << result;
  const Outcome again = sh(s + "report tiny --out " + dir + "/report");
  EXPECT_EQ(again.rc, 1) << again.output;
  const std::string withheld = rendered_dom(page, dir + "/page2.png");
  const auto at = withheld.find("id=\"withheld\"");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NE(withheld.find(victim, at), std::string::npos);
}

// A bisection study's page draws each point's chains as bracket ladders (one circle per trial,
// filled where it arrested, open where it flowed) and gives F_s(T), both from the store's data.
TEST(HtmlReport, ABisectionPageDrawsItsChainsAndFsOfT) {
  const std::string dir = wetsim::testing::fresh_test_dir("report_test", "bisection");
  std::ofstream(dir + "/bis.json") << wetsim::testing::tiny_bisection_study("bis").dump(2);
  const std::string s = kSweep + " --db " + dir + "/store/w.sqlite --jobs 2 ";
  const Outcome launched = sh(s + "launch " + dir + "/bis.json");
  ASSERT_EQ(launched.rc, 0) << launched.output;
  const Outcome rep = sh(s + "report bis --out " + dir + "/report");
  ASSERT_EQ(rep.rc, 0) << rep.output;
  const std::string dom = rendered_dom(dir + "/report/bis.html", dir + "/page.png");
  const json r = json::parse(sh(s + "results bis --json").output);
  ASSERT_EQ(r["points"].size(), 1u);
  const json& t = r["points"][0]["threshold_model"];
  const auto rows = table_rows(dom, "points");
  ASSERT_EQ(rows.size(), 1u);
  const auto& cells = rows.begin()->second;
  for (const char* key : {"F_s", "F_s_low", "F_s_high", "seeds", "trials", "T"})
    EXPECT_EQ(json::parse(cells.at(key)), t[key]) << key;
  // The ladders: one circle per trial of every chain, filled (the chain's colour) or white.
  std::size_t trials = 0, arrested = 0;
  for (const json& c : r["bisection_chains"]) {
    trials += c["trials"].size();
    for (const json& trial : c["trials"]) arrested += trial["outcome"] == "arrested";
  }
  ASSERT_GE(trials, 4u);
  const auto svg = dom.find("<svg class=\"ladder\"");
  ASSERT_NE(svg, std::string::npos);
  const std::string ladder = dom.substr(svg, dom.find("</svg>", svg) - svg);
  std::size_t circles = 0, open = 0;
  for (auto at = ladder.find("<circle"); at != std::string::npos; at = ladder.find("<circle", at + 1)) {
    ++circles;
    open += ladder.compare(ladder.find("fill=", at), 12, "fill=\"white\"") == 0;
  }
  EXPECT_EQ(circles, trials);
  std::size_t fluid = 0;
  for (const json& c : r["bisection_chains"])
    for (const json& trial : c["trials"]) fluid += trial["outcome"] == "fluid";
  EXPECT_EQ(open, fluid);
  EXPECT_GT(arrested, 0u);
  // F_s(T): a row per horizon of the model's by_T.
  const auto by_t = dom.find("id=\"by_T\"");
  ASSERT_NE(by_t, std::string::npos);
  const std::string table = dom.substr(by_t, dom.find("</table>", by_t) - by_t);
  std::size_t rows_t = 0;
  for (auto at = table.find("<tr><td"); at != std::string::npos; at = table.find("<tr><td", at + 1)) ++rows_t;
  EXPECT_EQ(rows_t, t["by_T"].size());
}

}  // namespace
