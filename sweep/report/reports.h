// `wetsweep status` and `wetsweep results`: read-only views of the store (they take no
// driver lock; SQLite in WAL mode lets them read while a driver writes).
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "report/collapse.h"
#include "report/threshold_report.h"
#include "report/verified_points.h"
#include "run_store.h"

namespace wetsweep {

// kTrials: results --trials; kRunsCsv, kRunsJson: results --runs-table [--json] (kRunsHistory:
// with --history, each run's attempts too).
enum class Format { kTable, kCsv, kJson, kTrials, kRunsCsv, kRunsJson, kRunsHistory };

// `status [STUDY] [--runs [--page N]]`: per study the counts, the worker time and ETA, and the
// runs that need a look (running, interrupted, failed; at most kStatusLines); with --runs
// every unfinished run, pending too, kStatusPage per page.
inline constexpr std::size_t kStatusLines = 20, kStatusPage = 100;
struct StatusOptions {
  int workers = 1;  // how many run at once locally (for the study-wide ETA)
  bool list_runs = false;
  int page = 1;
};
int print_status(const std::string& db, const std::optional<std::string>& study,
                 const StatusOptions& opt, std::ostream& out);
// `wetsweep collapse STUDY...`: the state points of the studies, y = F_s L/(8 eps) against
// the scaling variable of Eq. (15), and the two fits of collapse.h.
// The state points with an F_s of the named studies, as collapse points (collapse.h).
// Runs whose files fail verification are withheld and named on `err` (verified_points.h).
// `models`, if given, receives each point's threshold-model data by (study, point_json).
std::vector<CollapsePoint> collapse_points(
    const wetstore::Store& store, const std::vector<std::string>& studies, const std::string& wetsim,
    std::ostream& err,
    std::map<std::pair<std::string, std::string>, PointModelData>* models = nullptr);
// collapse.h's bootstrap of B over the points' seeds, `replicates` times (fixed RNG seed: the
// same answer every time).
PrefactorBootstrap bootstrap_prefactor(
    const std::vector<CollapsePoint>& pts,
    const std::map<std::pair<std::string, std::string>, PointModelData>& models, int replicates);
// The same for one study whose points and threshold models are already at hand (plot).
void add_collapse_points(const std::string& name, const ReportedPoints& reported,
                         const std::map<std::string, nlohmann::json>& models,
                         std::vector<CollapsePoint>& pts);
// One state point as JSON (results --json and the plot manifest): its axis values, phi, eps,
// L, the counts, Eq. (15)'s F_s, and F_s (with F_s L/(8 eps)) and F_f where measured.
nlohmann::json state_point_json(const wetstore::PointSummary& p);
// One collapse point as JSON (collapse --json and the plot manifest).
nlohmann::json collapse_point_json(const CollapsePoint& p);
// bootstrap > 0: B by bootstrap_prefactor beside the fits.
int print_collapse(const std::string& db, const std::vector<std::string>& studies, Format format,
                   const std::string& wetsim, std::ostream& out, int bootstrap = 0);
// `wetsweep plot STUDY... --out DIR`: writes DIR/manifest.json (state points, runs and their
// folders, the collapse fit) and runs the figure script on it (studies/figures.py,
// matplotlib), which writes every figure as PNG plus CSV and names each file.
// File names from a study's name: what is not a letter, digit, '_', '-' or '.' becomes '_'
// (a name may hold '/', quotes, anything printable).
std::string file_stem(const std::string& study);
int plot_figures(const std::string& db, const std::vector<std::string>& studies,
                 const std::string& out_dir, const std::string& script, const std::string& wetsim,
                 std::ostream& out);
// Exits 1 when runs were withheld (their files fail verification; they are named).
int print_results(const std::string& db, const std::string& study, Format format,
                  const std::string& wetsim, std::ostream& out, std::ostream& err);

}  // namespace wetsweep
