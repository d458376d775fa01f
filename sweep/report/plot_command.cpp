#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "common/store_access.h"
#include "report/collapse.h"
#include "report/fluidization.h"
#include "report/reports.h"
#include "report/threshold_report.h"
#include "report/verified_points.h"
#include "run_store.h"

namespace wetsweep {

namespace fs = std::filesystem;
using nlohmann::json;

std::string file_stem(const std::string& study) {
  std::string stem = study;
  for (char& c : stem) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  }
  return stem;
}

int plot_figures(const std::string& db, const std::vector<std::string>& studies,
                 const std::string& out_dir, const std::string& script, const std::string& wetsim,
                 std::ostream& out) {
  if (!fs::exists(script)) {
    throw wetstore::StoreError(fmt::format("{}: figure script not found (--script PATH)", script));
  }
  auto store = open_existing(db);
  const fs::path root = store->runs_folder();
  json manifest = {{"store", db}, {"studies", json::array()}};
  std::vector<CollapsePoint> collapse;  // gathered with each study's points: verified once
  for (const std::string& name : studies) {
    const auto id = std::optional<std::int64_t>(study_or_throw(*store, name));
    const json def = json::parse(store->study_definition(name));
    const std::string stem = file_stem(name);
    json s = {{"name", name},
              {"file_stem", stem},
              {"measurement", def.value("measurement", std::string("F_s"))},
              {"points", json::array()},
              {"runs", json::array()}};
    if (def.contains("figures")) s["figures"] = def["figures"];
    const ReportedPoints reported = reported_points(*store, *id, wetsim);
    print_withheld(name, reported.withheld, std::cerr);
    const auto models = threshold_points(*store, *id, reported.withheld);
    const auto fluidization = fluidization_points(*store, *id, reported.withheld);
    for (const auto& p : reported.points) {
      json j = state_point_json(p);
      if (const auto m = models.find(p.point_json); m != models.end()) {
        j["threshold_model"] = m->second;
        j["threshold_model"].erase("survival");  // the figures need the estimates only
      }
      if (const auto f = fluidization.find(p.point_json); f != fluidization.end())
        j["fluidization_model"] = f->second;
      s["points"].push_back(j);
    }
    add_collapse_points(name, reported, models, collapse);
    // Each run with what a legend names it by (state point, seed) and what it found.
    std::map<std::string, wetstore::RunResult> results;
    for (auto& res : store->results(*id)) results[res.run_id] = res;
    for (const auto& r : store->runs(*id)) {
      json run = {{"run_id", r.run_id},
                  {"dir", (root / r.run_id).string()},
                  {"state", wetstore::to_string(r.state)},
                  {"point", json::parse(r.point_json)},
                  {"phi", r.state_point.phi},
                  {"epsilon", r.state_point.epsilon},
                  {"L", r.state_point.L},
                  {"seed", r.seed},
                  {"outcome", nullptr},
                  {"withheld", reported.withheld.count(r.run_id) > 0}};
      if (const auto res = results.find(r.run_id); res != results.end())
        run["outcome"] = res->second.outcome;
      s["runs"].push_back(run);
    }
    manifest["studies"].push_back(s);
  }
  std::vector<CollapsePoint>& pts = collapse;
  if (pts.size() >= 2) {
    const LinearFit fit = fit_prefactor(pts);
    json c = {{"fit_B",
               {{"B", fit.B},
                {"B_se", fit.B_se},
                {"B_low", fit.B_low},
                {"B_high", fit.B_high},
                {"weighting", fit.weighting},
                {"n", fit.n}}},
              {"points", json::array()}};
    for (const auto& p : pts) c["points"].push_back(collapse_point_json(p));
    manifest["collapse"] = c;
  }
  fs::create_directories(out_dir);
  const fs::path m = fs::path(out_dir) / "manifest.json";
  std::ofstream(m) << manifest.dump(2) << "\n";
  out << m.string() << std::endl;
  out.flush();
  // Debian's interpreter, where python3-h5py and python3-matplotlib are installed (a python3
  // earlier on PATH, e.g. a pyenv one, lacks them).
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = fmt::format("{} '{}' '{}' '{}'", python, script, m.string(), out_dir);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    throw wetstore::StoreError(
        fmt::format("{} failed (status {}); is python3-matplotlib "
                    "installed (scripts/setup.sh installs it)?",
                    cmd, rc));
  }
  return 0;
}

}  // namespace wetsweep
