// The commands that read a store (sweep/report): verify, status, results, estimate, collapse,
// series, export, report, history, studies and forget; and schema, plot and pilot after the
// archive's commands, where `wetsweep --help` lists them.
#include <iostream>
#include <memory>
#include <optional>

#include "commands/command.h"
#include "driver/local/worker_pool.h"
#include "driver/pack/pilot.h"
#include "report/estimate_command.h"
#include "report/forget.h"
#include "report/html_report.h"
#include "report/reports.h"
#include "report/run_export.h"
#include "report/run_history.h"
#include "report/run_series.h"
#include "report/studies_list.h"
#include "report/verify.h"
#include "study/spec_oracle.h"
#include "study/study_schema.h"

namespace wetsweep {

namespace {

std::optional<std::string> only(const std::string& study) {
  return study.empty() ? std::nullopt : std::optional<std::string>(study);
}

int workers(const GlobalOptions& g) {
  return g.driver.jobs > 0 ? g.driver.jobs : WorkerPool::usable_cores();
}

Command verify_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "verify", "check every run folder against the store (checksums, results, specs)");
  auto study = std::make_shared<std::string>();
  sub->add_option("study", *study, "only this study");
  return {sub,
          [study, &g] {
            return printed(verify_runs(g.driver.db, only(*study), find_wetsim(g.driver.wetsim),
                                       std::cout));
          },
          true};
}

Command status_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand("status", "states and progress");
  auto study = std::make_shared<std::string>();
  auto o = std::make_shared<StatusOptions>();
  sub->add_option("study", *study, "only this study");
  sub->add_flag("--runs", o->list_runs, "list every unfinished run, pending ones too, 100 per page");
  sub->add_option("--page", o->page, "with --runs: which page (from 1)")
      ->check(CLI::Range(1, 100000000));
  return {sub,
          [study, o, &g] {
            o->workers = workers(g);
            return printed(print_status(g.driver.db, only(*study), *o, std::cout));
          },
          true};
}

Command results_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand("results", "critical forces per state point");
  struct Flags {
    std::string study;
    bool csv = false, json = false, trials = false, history = false, runs_table = false;
  };
  auto f = std::make_shared<Flags>();
  sub->add_option("study", f->study, "the study")->required();
  sub->add_flag("--csv", f->csv, "CSV of the state points");
  sub->add_flag("--json", f->json, "JSON of state points and runs");
  sub->add_flag("--trials", f->trials,
                "CSV of the protocol-I trials, one per row (for wetsweep estimate)");
  sub->add_flag("--history", f->history,
                "with --runs-table --json: each run's attempts (as wetsweep history)");
  sub->add_flag("--runs-table", f->runs_table,
                "one row per run (point, seed, outcome, forces, realised phi, dt, "
                "attempts, wall time): CSV, or JSON with --json; for pandas");
  return {sub,
          [f, &g] {
            const Format format = f->runs_table ? (!f->json      ? Format::kRunsCsv
                                                   : f->history ? Format::kRunsHistory
                                                                : Format::kRunsJson)
                                  : f->trials ? Format::kTrials
                                  : f->json   ? Format::kJson
                                              : (f->csv ? Format::kCsv : Format::kTable);
            return printed(print_results(g.driver.db, f->study, format,
                                         find_wetsim(g.driver.wetsim), std::cout, std::cerr));
          },
          true};
}

Command estimate_command(CLI::App& app, GlobalOptions&) {
  auto* sub = app.add_subcommand(
      "estimate", "the threshold model of F_s over trials files (results --trials), pooled");
  auto files = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("trials", *files, "trials files (CSV)")->required();
  sub->add_flag("--json", *json, "JSON of the points' threshold models");
  return {sub, [files, json] {
            return printed(print_estimate(*files, *json ? Format::kJson : Format::kTable,
                                          std::cout, std::cerr));
          }};
}

Command collapse_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand("collapse", "F_s L/(8 eps) against Eq. (15), fits of B");
  struct Flags {
    std::vector<std::string> studies;
    bool csv = false, json = false;
    // B's bootstrap over the seeds stands beside the weighted fit by default (issue 34): it
    // shows how far B moves with the packings drawn, whatever the points' intervals say.
    int bootstrap = 200;
  };
  auto f = std::make_shared<Flags>();
  sub->add_option("studies", f->studies, "studies to pool")->required();
  sub->add_flag("--csv", f->csv, "CSV of the points");
  sub->add_flag("--json", f->json, "JSON of the points and fits");
  sub->add_option("--bootstrap", f->bootstrap,
                  "B also by a bootstrap over each point's seeds, with this many replicates "
                  "(each refits every point's threshold model; 0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  return {sub,
          [f, &g] {
            return printed(print_collapse(
                g.driver.db, f->studies,
                f->json ? Format::kJson : (f->csv ? Format::kCsv : Format::kTable),
                find_wetsim(g.driver.wetsim), std::cout, f->bootstrap));
          },
          true};
}

Command series_command(CLI::App& app, GlobalOptions& g) {
  auto* sub =
      app.add_subcommand("series", "a run's time series (or --steps: its forcing steps) as CSV");
  auto run = std::make_shared<std::string>();
  auto steps = std::make_shared<bool>(false);
  sub->add_option("run", *run, "run id, or its first digits (as status prints them)")->required();
  sub->add_flag("--steps", *steps, "the forcing steps instead of the time series");
  return {sub, [run, steps, &g] {
            return printed(print_run_series(g.driver.db, *run, *steps,
                                            find_wetsim(g.driver.wetsim), std::cout));
          }};
}

Command export_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "export",
      "a run's snapshots for OVITO, ParaView, ASE and MDAnalysis and its time series as CSV "
      "(wetsim export of the run's folder; see wetsim export --help)");
  struct Flags {
    std::string run, frames, time, out;
    std::vector<std::string> formats;
  };
  auto f = std::make_shared<Flags>();
  sub->add_option("run", f->run, "run id, or its first digits")->required();
  sub->add_option("--format", f->formats, "xyz, lammps, vtk, csv or all (repeat it)")->required();
  sub->add_option("--frames", f->frames, "all, I, I:J or I:J:K");
  sub->add_option("--time", f->time, "T0:T1 in tau");
  sub->add_option("--out", f->out, "the folder to write (default: the run's export/)");
  return {sub, [f, &g] {
            std::vector<std::string> args;
            for (const std::string& x : f->formats) args.insert(args.end(), {"--format", x});
            if (!f->frames.empty()) args.insert(args.end(), {"--frames", f->frames});
            if (!f->time.empty()) args.insert(args.end(), {"--time", f->time});
            if (!f->out.empty()) args.insert(args.end(), {"--out", f->out});
            return export_store_run(g.driver.db, f->run, args, find_wetsim(g.driver.wetsim));
          }};
}

Command report_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "report", "a self-contained HTML page per study (figures beside it); --all: and an index");
  auto report = std::make_shared<ReportOptions>();
  auto script = std::make_shared<std::string>();
  report->out_dir = "report";
  sub->add_option("studies", report->studies, "studies to report on");
  sub->add_flag("--all", report->all, "every study of the store, and DIR/index.html");
  sub->add_option("--out", report->out_dir, "folder for the pages (default: report)");
  sub->add_option("--script", *script, "the figure script (as for plot)");
  return {sub,
          [report, script, &g] {
            if (report->studies.empty() == !report->all) {
              std::cerr << "wetsweep report: name the studies, or give --all\n";
              return 2;
            }
            report->db = g.driver.db;
            report->wetsim = find_wetsim(g.driver.wetsim);
            report->figure_script = script->empty() ? g.figure_script : *script;
            report->workers = workers(g);
            return printed(write_reports(*report, std::cout));
          },
          true};
}

Command history_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "history", "every attempt of a run: where, when, how it ended, why, the step reached");
  auto run = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("run", *run, "run id, or its first digits")->required();
  sub->add_flag("--json", *json, "JSON");
  return {sub, [run, json, &g] {
            return printed(print_history(g.driver.db, *run, *json, std::cout));
          }};
}

Command studies_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand("studies", "the store's studies, with their runs per state");
  auto json = std::make_shared<bool>(false);
  sub->add_flag("--json", *json, "JSON, one object per study");
  return {sub, [json, &g] { return printed(print_studies(g.driver.db, *json, std::cout)); }};
}

Command forget_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "forget", "remove a study from the store (its run folders too with --delete-runs)");
  auto study = std::make_shared<std::string>();
  auto delete_runs = std::make_shared<bool>(false);
  sub->add_option("study", *study, "the study")->required();
  sub->add_flag("--delete-runs", *delete_runs,
                "also delete the run folders of the runs that go (says how many and "
                "how large first)");
  return {sub, [study, delete_runs, &g] {
            return printed(forget(*study, *delete_runs, g.driver, std::cout));
          }};
}

Command schema_command(CLI::App& app, GlobalOptions&) {
  auto* sub =
      app.add_subcommand("schema", "print the JSON Schema (draft 2020-12) of a study definition");
  return {sub, [] {
            std::cout << study_schema().dump(2) << "\n";
            return printed(0);
          }};
}

Command plot_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand("plot", "figures (PNG + CSV) of studies, named as written");
  struct Flags {
    std::vector<std::string> studies;
    std::string out = "figures", script;
  };
  auto f = std::make_shared<Flags>();
  sub->add_option("studies", f->studies, "studies to draw")->required();
  sub->add_option("--out", f->out, "folder for the figures (default: figures)");
  sub->add_option("--script", f->script,
                  "the figure script (default: the installed one, else studies/figures.py of the "
                  "source tree wetsweep was built from)");
  return {sub,
          [f, &g] {
            return plot_figures(g.driver.db, f->studies, f->out,
                                f->script.empty() ? g.figure_script : f->script,
                                find_wetsim(g.driver.wetsim), std::cout);
          },
          true};
}

Command pilot_command(CLI::App& app, GlobalOptions&) {
  auto* sub = app.add_subcommand(
      "pilot",
      "inside a packed Slurm allocation (the driver submits it): run ready runs of the pool back "
      "to back on this node's CPUs until none is left or the warning signal comes");
  auto pilot = std::make_shared<PilotOptions>();
  auto pool = std::make_shared<std::string>();
  sub->add_option("--pool", *pool, "the pool folder (RUNS/slurm/pool)")->required();
  sub->add_option("--cpus", pilot->cpus, "CPUs to run on")->check(CLI::Range(1, 4096));
  sub->add_option("--walltime", pilot->walltime_seconds,
                  "the allocation's time limit in seconds (0: none)")
      ->check(CLI::Range(0.0, 1e9));
  sub->add_option("--signal-seconds", pilot->signal_seconds,
                  "the warning signal comes this long before the limit")
      ->check(CLI::Range(0.0, 1e9));
  sub->add_option("--idle-seconds", pilot->idle_seconds,
                  "how long to wait for work when none can start (default 60)")
      ->check(CLI::Range(0.0, 1e9));
  sub->add_flag("--start-late", pilot->start_late,
                "start a run that will not end before the warning (it checkpoints then)");
  return {sub, [pilot, pool] {
            pilot->pool = *pool;
            return run_pilot(*pilot);
          }};
}

}  // namespace

std::vector<Command> report_commands(CLI::App& app, GlobalOptions& g) {
  return {verify_command(app, g),  status_command(app, g),  results_command(app, g),
          estimate_command(app, g), collapse_command(app, g), series_command(app, g),
          export_command(app, g),  report_command(app, g),  history_command(app, g),
          studies_command(app, g), forget_command(app, g)};
}

std::vector<Command> tail_commands(CLI::App& app, GlobalOptions& g) {
  return {schema_command(app, g), plot_command(app, g), pilot_command(app, g)};
}

}  // namespace wetsweep
