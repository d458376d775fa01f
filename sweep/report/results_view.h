// `wetsweep results STUDY`: what a study's results are, gathered from the store once, and the
// three ways to print them (--json, --csv, a table). Gathering and printing are apart so that
// every format shows the same numbers, taken in one place.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "report/run_rows.h"
#include "report/verified_points.h"
#include "run_store.h"

namespace wetsweep {

struct ResultsView {
  std::string study;
  std::vector<wetstore::PointSummary> points;  // the store's summaries, by phi, eps, L
  nlohmann::json points_json;  // each as state_point_json, with what it cost (wall_seconds)
  nlohmann::json runs_json;    // each run: state, seed, forces, its role (trial, branch)
  nlohmann::json chains_json;  // bisection chains with their trials; empty for other studies
  // F_s per point from the threshold model over the chains' trials (threshold_report.h).
  std::map<std::string, nlohmann::json> threshold;
  // F_f per point from the same model over the ramps' F_f brackets (fluidization.h).
  std::map<std::string, nlohmann::json> fluidization;
  std::map<std::string, std::string> withheld;  // runs left out: their files fail verification
  std::vector<RunRow> rows;                      // one per run (run_rows.h)
  // Per point, the runs that end at a fixed force: outcomes, <Delta v_y>, arrest times.
  std::map<std::string, nlohmann::json> fixed_force;
  // What made each finished run's last session (done and failed runs, none withheld).
  std::vector<std::optional<wetcontract::BuildRecord>> builds() const {
    std::vector<std::optional<wetcontract::BuildRecord>> out;
    for (const RunRow& r : rows)
      if (r.outcome && r.withheld.empty()) out.push_back(r.build);
    return out;
  }
};

// `reported` gives the points and the withheld runs (verified_points.h).
ResultsView gather_results(const wetstore::Store& store, std::int64_t study_id,
                           const std::string& study, ReportedPoints reported);

void print_results_json(const ResultsView& v, std::ostream& out);
void print_results_csv(const ResultsView& v, std::ostream& out);  // the points only
void print_results_table(const ResultsView& v, std::ostream& out);
// `results --runs-table`: one row per run, CSV or JSON (run_rows.h).
// With `store` (results --runs-table --json --history): each run's attempts too.
void print_run_rows(const ResultsView& v, bool as_json, std::ostream& out,
                    const wetstore::Store* store = nullptr);

}  // namespace wetsweep
