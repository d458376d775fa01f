#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "common/store_access.h"
#include "estimate/seed_bootstrap.h"
#include "estimate/threshold_fit.h"
#include "estimate/threshold_likelihood.h"
#include "report/collapse.h"
#include "report/eq15.h"
#include "report/reports.h"
#include "report/threshold_report.h"
#include "report/verified_points.h"
#include "run_store.h"

namespace wetsweep {

void add_collapse_points(const std::string& name, const ReportedPoints& reported,
                         const std::map<std::string, nlohmann::json>& models,
                         std::vector<CollapsePoint>& pts) {
  for (const auto& p : reported.points) {
    const wetstore::StatePoint& sp = p.state_point;
    if (p.n_Fs == 0 || !(sp.phi < kPaperPhiRcp)) continue;
    CollapsePoint c;
    c.study = name;
    c.point_json = p.point_json;
    c.state_point = sp;
    c.n = p.n_Fs;
    c.Fs = p.Fs_mean;
    c.Fs_se = p.Fs_se;
    const double scale = sp.L / (8.0 * sp.epsilon);
    c.y = p.Fs_mean * scale;
    c.y_se = p.n_Fs > 1 ? p.Fs_se * scale : 0.0;
    c.y_low = c.y_high = c.y;
    if (c.y_se > 0) {  // the mean's 95 % interval over the runs: t_{n-1}, not 1.96
      const double t = student_t975(p.n_Fs - 1);
      c.y_low = c.y - t * c.y_se;
      c.y_high = c.y + t * c.y_se;
    }
    // The threshold model's F_s where it has one: it is what results prints. Only its fitted
    // interval is a 95 % interval and weighs the point; a fallback's bracket hull is kept as
    // the point's range but gives it no weight (fit_prefactor leaves it out and names it).
    if (const auto m = models.find(p.point_json);
        m != models.end() && m->second["F_s"].is_number()) {
      const nlohmann::json& t = m->second;
      c.Fs = t["F_s"].get<double>();
      c.y = c.Fs * scale;
      c.y_low = t["F_s_low"].get<double>() * scale;
      c.y_high = t["F_s_high"].get<double>() * scale;
      c.statistical = t.value("statistical", false);
      c.y_se = c.statistical ? (c.y_high - c.y_low) / (2 * kZ975) : 0.0;
      c.Fs_se = c.y_se / scale;
      c.source = c.statistical ? "threshold model" : "threshold model, bracket hull (no interval)";
    } else {
      c.statistical = c.y_se > 0;  // mean +- se over the runs
    }
    c.x = scaling_variable(sp.phi, sp.epsilon, kPaperPhiRcp);
    pts.push_back(c);
  }
}

std::vector<CollapsePoint> collapse_points(
    const wetstore::Store& store, const std::vector<std::string>& studies, const std::string& wetsim,
    std::ostream& err, std::map<std::pair<std::string, std::string>, PointModelData>* models) {
  std::vector<CollapsePoint> pts;
  for (const std::string& name : studies) {
    const auto id = std::optional<std::int64_t>(study_or_throw(store, name));
    const ReportedPoints reported = reported_points(store, *id, wetsim);
    print_withheld(name, reported.withheld, err);
    add_collapse_points(name, reported, threshold_points(store, *id, reported.withheld), pts);
    if (models) {
      for (auto& [point, d] : point_model_data(store, *id, reported.withheld))
        (*models)[{name, point}] = std::move(d);
    }
  }
  return pts;
}

PrefactorBootstrap bootstrap_prefactor(
    const std::vector<CollapsePoint>& pts,
    const std::map<std::pair<std::string, std::string>, PointModelData>& models, int replicates) {
  PrefactorBootstrap b;
  std::vector<const PointModelData*> data(pts.size(), nullptr);
  double sxx = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    sxx += pts[i].x * pts[i].x;
    const auto m = models.find({pts[i].study, pts[i].point_json});
    if (m == models.end() || m->second.trials.empty()) continue;
    data[i] = &m->second;
    std::set<std::int64_t> seeds;
    for (const ThresholdTrial& t : m->second.trials) seeds.insert(t.seed);
    const int n = static_cast<int>(seeds.size());
    b.min_seeds = b.resampled_points == 0 ? n : std::min(b.min_seeds, n);
    ++b.resampled_points;
  }
  if (pts.empty() || !(sxx > 0)) return b;
  std::mt19937_64 rng(20261224);  // fixed: the same answer every time
  std::vector<double> Bs;
  for (int r = 0; r < replicates; ++r) {
    double sxy = 0;
    bool ok = true;
    for (std::size_t i = 0; i < pts.size() && ok; ++i) {
      double y = pts[i].y;
      if (data[i]) {
        FitOptions fast = model_fit_options(*data[i]);
        fast.sigma_interval = false;  // only F_s is needed of each refit
        const ThresholdEstimate e =
            estimate_threshold(resample_seeds(data[i]->trials, rng), data[i]->horizon, fast);
        ok = e.has_estimate;
        y = e.Fs * pts[i].state_point.L / (8.0 * pts[i].state_point.epsilon);
      }
      sxy += pts[i].x * y;
    }
    if (!ok) {
      ++b.skipped;
      continue;
    }
    Bs.push_back(sxy / sxx);
  }
  b.replicates = static_cast<int>(Bs.size());
  if (Bs.empty()) return b;
  std::sort(Bs.begin(), Bs.end());
  const auto quantile = [&](double q) {
    const double at = q * (Bs.size() - 1);
    const std::size_t k = static_cast<std::size_t>(at);
    return k + 1 < Bs.size() ? Bs[k] + (at - k) * (Bs[k + 1] - Bs[k]) : Bs[k];
  };
  b.B_low = quantile(0.025);
  b.B_median = quantile(0.5);
  b.B_high = quantile(0.975);
  return b;
}

nlohmann::json collapse_point_json(const CollapsePoint& p) {
  const wetstore::StatePoint& sp = p.state_point;
  nlohmann::json j = {{"study", p.study},  {"phi", sp.phi},    {"epsilon", sp.epsilon},
                      {"L", sp.L},         {"n", p.n},         {"Fs", p.Fs},
                      {"y", p.y},          {"y_low", p.y_low}, {"y_high", p.y_high},
                      {"x", p.x},          {"fit", p.fit},     {"residual", p.residual},
                      {"source", p.source}, {"statistical", p.statistical},
                      {"weighted", p.weighted}};
  // No standard error is null, never a bare 0 (one run, or runs that all agree).
  j["Fs_se"] = p.Fs_se > 0 ? nlohmann::json(p.Fs_se) : nlohmann::json(nullptr);
  j["y_se"] = p.y_se > 0 ? nlohmann::json(p.y_se) : nlohmann::json(nullptr);
  return j;
}

int print_collapse(const std::string& db, const std::vector<std::string>& studies, Format format,
                   const std::string& wetsim, std::ostream& out, int bootstrap) {
  auto store = open_existing(db);
  std::map<std::pair<std::string, std::string>, PointModelData> models;
  std::vector<CollapsePoint> pts =
      collapse_points(*store, studies, wetsim, std::cerr, bootstrap > 0 ? &models : nullptr);
  if (pts.empty()) {
    out << "no state point with an F_s in " << fmt::format("{}", fmt::join(studies, ", ")) << "\n";
    return 1;
  }
  const LinearFit lin = fit_prefactor(pts);
  const FreeFit free = fit_free(pts);
  const PrefactorBootstrap boot =
      bootstrap > 0 ? bootstrap_prefactor(pts, models, bootstrap) : PrefactorBootstrap{};
  const std::string boot_method = fmt::format(
      "percentile bootstrap over each point's seeds ({} of {} points resampled, the threshold "
      "model refitted; the others fixed), unweighted fit through the origin; it sees only the "
      "seeds a point has (at least {} here), so with few it is narrower than the truth",
      boot.resampled_points, pts.size(), boot.min_seeds);

  if (format == Format::kJson) {
    nlohmann::json j;
    // One point: no scatter, no interval; null, never a bare 0 or NaN.
    const auto bound = [&](double v) { return lin.n > 1 ? nlohmann::json(v) : nlohmann::json(); };
    j["fit_B"] = {{"B", lin.B},
                  {"B_se", lin.n > 1 ? nlohmann::json(lin.B_se) : nlohmann::json()},
                  {"B_low", bound(lin.B_low)},
                  {"B_high", bound(lin.B_high)},
                  {"interval", "95 %: B -+ t_{n-1} B_se"},
                  {"weighting", lin.weighting},
                  {"rms", lin.rms},
                  {"n", lin.n},
                  {"phi_rcp", kPaperPhiRcp},
                  {"alpha", 0.5},
                  {"paper_B", kPaperB}};
    if (lin.weighting == "intervals") j["fit_B"]["chi2_per_dof"] = lin.chi2_per_dof;
    if (!lin.note.empty()) j["fit_B"]["note"] = lin.note;
    if (bootstrap > 0) {
      j["fit_B_bootstrap"] = {{"replicates", boot.replicates},
                              {"skipped", boot.skipped},
                              {"resampled_points", boot.resampled_points},
                              {"min_seeds", boot.min_seeds},
                              {"method", boot_method}};
      if (boot.replicates > 0) {
        j["fit_B_bootstrap"]["B_low"] = boot.B_low;
        j["fit_B_bootstrap"]["B_median"] = boot.B_median;
        j["fit_B_bootstrap"]["B_high"] = boot.B_high;
      }
    }
    j["fit_free"] = {{"converged", free.converged},
                     {"B", free.B},
                     {"B_se", free.B_se},
                     {"phi_rcp", free.phi_rcp},
                     {"phi_rcp_se", free.phi_rcp_se},
                     {"alpha", free.alpha},
                     {"alpha_se", free.alpha_se},
                     {"rms", free.rms},
                     {"n", free.n},
                     {"weighting", free.weighting},
                     {"note", free.note}};
    if (!free.converged) {  // no fit: its parameters are unknown, not 0
      for (const char* k : {"B", "B_se", "phi_rcp", "phi_rcp_se", "alpha", "alpha_se", "rms"}) {
        j["fit_free"][k] = nullptr;
      }
    }
    for (const auto& p : pts) j["points"].push_back(collapse_point_json(p));
    out << j.dump(2) << "\n";
    return 0;
  }
  if (format == Format::kCsv) {
    out << "study,phi,epsilon,L,n,Fs,Fs_se,Fs_L_over_8eps,se,low,high,statistical,weighted,x,fit,"
           "residual,source\n";
    // Numbers with the twelve digits they carry, as every CSV of results prints them: the
    // arithmetic's last bits (F_s L / (8 eps) = 1.9687500000000002) are not data.
    const auto num = [](double v) { return fmt::format("{:.12g}", v); };
    const auto se = [&](double v) { return v > 0 ? num(v) : std::string(); };
    for (const auto& p : pts) {
      const wetstore::StatePoint& sp = p.state_point;
      out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p.study,
                         num(sp.phi), num(sp.epsilon), num(sp.L), p.n, num(p.Fs), se(p.Fs_se),
                         num(p.y), se(p.y_se), num(p.y_low), num(p.y_high), p.statistical,
                         p.weighted, num(p.x), num(p.fit), num(p.residual), p.source);
    }
    return 0;
  }
  out << fmt::format(
      "data collapse of Eq. (15): y = F_s L/(8 eps) against x = -ln sqrt(2 eps) "
      "sqrt(phi/(0.84 - phi))\n");
  out << fmt::format("{:<12} {:>6} {:>7} {:>5} {:>3} {:>8} {:>22} {:>7} {:>7} {:>8}  {}\n", "study",
                     "phi", "eps", "L", "n", "y", "[95 %] or (hull)", "x", "B x", "residual",
                     "y from");
  for (const auto& p : pts) {
    // A fallback's bracket hull in parentheses: a range, not a 95 % interval.
    const std::string interval =
        p.y_high > p.y_low
            ? (p.statistical ? fmt::format("[{:.3f}, {:.3f}]", p.y_low, p.y_high)
                             : fmt::format("({:.3f}, {:.3f}) hull", p.y_low, p.y_high))
        : p.y_se > 0 ? fmt::format("+-{:.3f} (se)", p.y_se)
                     : std::string("none");
    out << fmt::format(
        "{:<12} {:>6.3f} {:>7.4g} {:>5.4g} {:>3} {:>8.3f} {:>22} {:>7.3f} {:>7.3f} {:>8.3f}  {}\n",
        p.study, p.state_point.phi, p.state_point.epsilon, p.state_point.L, p.n, p.y, interval, p.x,
        p.fit, p.residual, p.source);
  }
  out << fmt::format(
      "fit y = B x (phi_rcp = 0.84, alpha = 1/2): B = {:.4f} +- {:.4f}, {}, "
      "over {} points, {}, rms residual {:.3f}; paper B = 0.45 +- 0.05\n",
      lin.B, lin.B_se,
      lin.n > 1 ? fmt::format("95 % [{:.4f}, {:.4f}]", lin.B_low, lin.B_high)
                : std::string("no interval (one point)"),
      lin.n,
      lin.weighting == "intervals"
          ? fmt::format("weighted by the points' intervals (chi^2/dof {:.2f})", lin.chi2_per_dof)
          : lin.note,
      lin.rms);
  if (bootstrap > 0) {
    out << (boot.replicates > 0
                ? fmt::format("B by bootstrap ({} replicates, {} skipped): median {:.4f}, 95 % "
                              "[{:.4f}, {:.4f}]; {}\n",
                              boot.replicates, boot.skipped, boot.B_median, boot.B_low, boot.B_high,
                              boot_method)
                : fmt::format("B by bootstrap: no replicate gave every point an estimate ({} "
                              "skipped)\n",
                              boot.skipped));
  }
  if (free.note.empty() || free.converged) {
    out << fmt::format(
        "fit with phi_rcp and alpha free: B = {:.4f} +- {:.4f}, phi_rcp = {:.4f} "
        "+- {:.4f}, alpha = {:.3f} +- {:.3f}, rms {:.3f}\n",
        free.B, free.B_se, free.phi_rcp, free.phi_rcp_se, free.alpha, free.alpha_se, free.rms);
  } else {
    out << "fit with phi_rcp and alpha free: " << free.note << "\n";
  }
  return 0;
}

}  // namespace wetsweep
