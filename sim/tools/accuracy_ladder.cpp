#include "tools/accuracy_ladder.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>

#include "engine/engine.h"
#include "engine/forcing_plan.h"
#include "io/h5_run_file.h"
#include "tools/ladder_verdict.h"

namespace wetsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Scene {
  std::string name;  // "repulsion" or "capillary"
  double phi;
  bool capillary;
  double F_e;  // of the measurement (0: energy is conserved)
};

struct Row {
  Scene scene;
  double exponent = 0;
  std::string integrator;
  double dt = 0;
  std::string status = "ok";
  double energy_error_per_tau = kNaN;  // repulsion-only
  double trajectory_deviation = kNaN;  // RMS at t = 1 against dt / 16
  double dvy = kNaN, dvy_se = kNaN;    // capillary: <Delta v_y> and its standard error
  double dvy_relative_error = kNaN;    // against the smallest rung
  double balance_residual = kNaN;      // capillary: |residual| / throughput at the end
  double wall_per_tau = kNaN;
};

RunSpec scene_spec(const LadderOptions& opt, const Scene& sc, double exponent,
                   const std::string& integrator, double dt, double F_e, double duration) {
  RunSpec s;
  s.model.L = opt.L;
  s.model.phi = sc.phi;
  s.model.exponent = exponent;
  s.model.capillary = sc.capillary;
  set_ladder_integrator(s.numerics, integrator);
  s.numerics.dt = dt;
  s.preparation.inflation_time = 20;
  s.preparation.relax_max_time = 1000;
  // At phi = 0.84 (random close packing) a = 3/2 disks stay pressed at ~1 % overlap: the
  // start state need only be a packing at rest, not a relaxed one.
  s.preparation.relax_max_overlap = 0.05;
  ForcingStage f;
  f.schedule = "fixed";
  f.F_e = F_e;
  f.duration = duration;
  s.forcing.stages = {f};
  s.output.series_every = 1.0;
  s.output.sample_every = 0.05;
  return s;
}

// Runs an engine to its end, handing every series row to `row`.
void run_to_end(Engine& e, const std::function<void(const SeriesRow&)>& row = {}) {
  e.advance([&] {
    if (row) {
      for (const SeriesRow& r : e.state().pending.series) row(r);
    }
    e.state().pending.clear();
    return false;
  });
  if (row) {
    for (const SeriesRow& r : e.state().pending.series) row(r);
  }
  e.state().pending.clear();
}

double kinetic_energy(const Engine& e) {
  const State& s = e.state();
  double k = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    k += 0.5 * e.forces().species().mass(s.species[i]) * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
  }
  return k;
}

// Unwrapped positions by disk id.
std::vector<double> positions_by_id(const Engine& e) {
  const State& s = e.state();
  const double L = e.spec().model.L;
  std::vector<double> out(2 * s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    out[2 * s.id[i]] = s.x[i] + L * s.image_x[i];
    out[2 * s.id[i] + 1] = s.y[i] + L * s.image_y[i];
  }
  return out;
}

// The common start of every rung: protocol I, then `tau` of the scene's driving at the
// smallest step, so the packing moves (repulsion: heated by a strong field) or flows.
StoredSnapshot start_state(const LadderOptions& opt, const Scene& sc, double exponent, double F_e,
                           double tau) {
  const double dt = *std::min_element(opt.dts.begin(), opt.dts.end());
  Engine e(scene_spec(opt, sc, exponent, "verlet", dt, F_e, tau));
  e.initialise();
  run_to_end(e);
  return {e.header(""), e.snapshot()};
}

std::vector<double> run_positions(const LadderOptions& opt, const Scene& sc, double exponent,
                                  const std::string& integrator, double dt,
                                  const StoredSnapshot& start) {
  Engine e(scene_spec(opt, sc, exponent, integrator, dt, sc.F_e, 1.0));
  e.initialise_from_snapshot(start);
  run_to_end(e);
  return positions_by_id(e);
}

double rms_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double ss = 0;
  for (std::size_t k = 0; k < a.size(); ++k) ss += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(ss / static_cast<double>(a.size() / 2));
}

void measure(const LadderOptions& opt, Row& row, const StoredSnapshot& start) {
  using Clock = std::chrono::steady_clock;
  const Scene& sc = row.scene;
  try {
    const double tau = sc.capillary ? opt.average_tau : opt.energy_tau;
    Engine e(scene_spec(opt, sc, row.exponent, row.integrator, row.dt, sc.F_e, tau));
    e.initialise_from_snapshot(start);
    const double k0 = kinetic_energy(e);
    std::vector<SeriesRow> rows;
    const auto t0 = Clock::now();
    run_to_end(e, [&](const SeriesRow& r) { rows.push_back(r); });
    row.wall_per_tau = std::chrono::duration<double>(Clock::now() - t0).count() / tau;
    if (rows.empty()) throw std::runtime_error("no series rows");
    const SeriesRow& last = rows.back();
    if (sc.capillary) {
      double sum = 0;
      for (const SeriesRow& r : rows) sum += r.dvy;
      row.dvy = sum / static_cast<double>(rows.size());
      // Blocks of 50 tau: longer than the correlation time of Delta v_y in the fluid.
      const std::size_t block = 50, nb = rows.size() / block;
      if (nb >= 2) {
        std::vector<double> means(nb, 0.0);
        for (std::size_t b = 0; b < nb; ++b) {
          for (std::size_t k = 0; k < block; ++k) means[b] += rows[b * block + k].dvy / block;
        }
        double m = 0, ss = 0;
        for (double x : means) m += x / static_cast<double>(nb);
        for (double x : means) ss += (x - m) * (x - m);
        row.dvy_se = std::sqrt(ss / static_cast<double>(nb - 1) / static_cast<double>(nb));
      }
      const double throughput = last.injected + std::fabs(last.bridge_loss);
      row.balance_residual = throughput > 0 ? std::fabs(last.energy_residual) / throughput : kNaN;
    } else {
      // The largest excursion, not the end value: the error of a symplectic scheme oscillates.
      double worst = 0;
      for (const SeriesRow& r : rows) worst = std::max(worst, std::fabs(r.energy_residual));
      row.energy_error_per_tau = worst / (k0 * last.t);
    }
    const auto coarse = run_positions(opt, sc, row.exponent, row.integrator, row.dt, start);
    const auto fine = run_positions(opt, sc, row.exponent, row.integrator, row.dt / 16, start);
    row.trajectory_deviation = rms_difference(coarse, fine);
  } catch (const InstabilityError& err) {
    row.status = fmt::format("unstable at step {}: {}", err.step, err.cause);
  } catch (const std::exception& err) {
    row.status = fmt::format("failed: {}", err.what());
  }
}

std::string cell(double v, const char* f = "{:.3e}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : "-";
}

std::string percent(double v) { return std::isfinite(v) ? fmt::format("{:.2f}%", 100 * v) : "-"; }

}  // namespace

int accuracy_ladder(const LadderOptions& opt) {
  const std::vector<Scene> scenes{{"repulsion", 0.70, false, 0.0},
                                  {"repulsion", 0.84, false, 0.0},
                                  {"capillary", 0.70, true, 0.015}};
  std::vector<Row> rows;
  std::cout << fmt::format(
      "wetsim bench accuracy: L = {}, dt ladder of {} rungs; repulsion-only: energy over {} tau, "
      "capillary: <Delta v_y> over {} tau at F_e = 0.015\n",
      opt.L, opt.dts.size(), opt.energy_tau, opt.average_tau);
  std::cout << fmt::format(
      "{:<9} {:>4} {:>4} {:<11} {:>8} {:>11} {:>11} {:>8} {:>8} {:>9} {:>10} "
      "{:>9}  {}\n",
      "scene", "phi", "a", "integ", "dt", "dE/E/tau", "dev(t=1)", "<dvy>", "se", "rel.err",
      "balance", "wall/tau", "status");
  for (const Scene& sc : scenes) {
    for (double a : opt.exponents) {
      StoredSnapshot start;
      try {
        start = sc.capillary ? start_state(opt, sc, a, sc.F_e, opt.warmup_tau)
                             : start_state(opt, sc, a, 0.05, 20);
      } catch (const std::exception& err) {
        std::cout << fmt::format("{:<9} {:>4} {:>4} no start state: {}\n", sc.name, sc.phi, a,
                                 err.what());
        continue;
      }
      for (const std::string& integ : opt.integrators) {
        const std::size_t first = rows.size();
        for (double dt : opt.dts) {
          Row r;
          r.scene = sc;
          r.exponent = a;
          r.integrator = integ;
          r.dt = dt;
          measure(opt, r, start);
          rows.push_back(r);
        }
        // <Delta v_y> against the smallest stable rung of this integrator and exponent.
        const Row* ref = nullptr;
        for (std::size_t k = first; k < rows.size(); ++k) {
          if (rows[k].status == "ok" && (!ref || rows[k].dt < ref->dt)) ref = &rows[k];
        }
        for (std::size_t k = first; k < rows.size(); ++k) {
          Row& r = rows[k];
          if (ref && sc.capillary && r.status == "ok") {
            r.dvy_relative_error = std::fabs(r.dvy - ref->dvy) / std::fabs(ref->dvy);
          }
          std::cout << fmt::format(
              "{:<9} {:>4} {:>4} {:<11} {:>8.2e} {:>11} {:>11} {:>8} {:>8} {:>9} {:>10} {:>9}  "
              "{}\n",
              sc.name, sc.phi, a, integ, r.dt, cell(r.energy_error_per_tau),
              cell(r.trajectory_deviation), cell(r.dvy, "{:.4f}"), cell(r.dvy_se, "{:.4f}"),
              percent(r.dvy_relative_error), percent(r.balance_residual),
              cell(r.wall_per_tau, "{:.3f}"), r.status);
        }
      }
    }
  }
  // The verdict (ladder_verdict.h) against the engine's default dt for the same scene.
  std::vector<LadderRung> rungs;
  for (const Row& r : rows) {
    if (!r.scene.capillary) continue;
    rungs.push_back(
        {r.integrator, r.exponent, r.dt, r.status == "ok", r.dvy, r.dvy_se, r.balance_residual});
  }
  std::cout << "\nverdict (capillary scene; 1 % tolerance, or two standard errors of <Delta v_y>"
               " where the noise is larger):\n";
  for (const LadderVerdict& v : ladder_verdicts(rungs)) {
    RunSpec spec = scene_spec(opt, scenes[2], v.exponent, v.integrator, 0.0, 0.015, 1.0);
    const double dflt = Engine(spec).dt();
    const bool follows = v.dt > 0 && std::fabs(dflt - v.dt) <= 1e-9 * v.dt;
    std::cout << fmt::format(
        "  {:<11} a = {}: <Delta v_y> within 1 % up to dt = {:.2g}, energy balance within 1 % up "
        "to {:.2g}: dt = {:.2g}; the engine's default here is {:.2g} ({})\n",
        v.integrator, v.exponent, v.dt_dvy, v.dt_balance, v.dt, dflt,
        follows ? "follows" : (dflt < v.dt ? "smaller: safe, slower" : "LARGER: check it"));
  }
  if (!opt.csv.empty()) {
    std::ofstream out(opt.csv);
    out << "scene,phi,exponent,integrator,dt,status,energy_error_per_tau,trajectory_deviation,"
           "dvy,dvy_se,dvy_relative_error,balance_residual,wall_s_per_tau\n";
    auto v = [](double x) { return std::isfinite(x) ? fmt::format("{:.9g}", x) : std::string(); };
    for (const Row& r : rows) {
      out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.scene.name, r.scene.phi,
                         r.exponent, r.integrator, r.dt, r.status == "ok" ? "ok" : "unstable",
                         v(r.energy_error_per_tau), v(r.trajectory_deviation), v(r.dvy),
                         v(r.dvy_se), v(r.dvy_relative_error), v(r.balance_residual),
                         v(r.wall_per_tau));
    }
    if (!out) {
      std::cerr << "wetsim bench accuracy: cannot write " << opt.csv << "\n";
      return 4;
    }
    std::cout << "rows written to " << opt.csv << "\n";
  }
  return 0;
}

}  // namespace wetsim
