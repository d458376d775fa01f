// wetsweep: studies over phi, eps, L and seeds, run on the local cores, stored in SQLite.
//   wetsweep launch STUDY.json       register the study's runs and run what is not done
//   wetsweep resume [STUDY]          continue every unfinished run (after Ctrl-C, kill -9, reboot)
//   wetsweep sync [STUDY]            one pass over the Slurm studies: book ended jobs, submit
//   wetsweep verify [STUDY]          every run folder checked against the store
//   wetsweep status [STUDY]          counts per state; progress of unfinished runs
//   wetsweep results STUDY [--csv|--json|--trials]   F_s, F_f per state point beside Eq. (15)
//   wetsweep estimate TRIALS.csv... [--json]  the threshold model over pooled trials files
//   wetsweep schema                            the JSON Schema of a study definition
//   wetsweep collapse STUDY... [--csv|--json] the data collapse and the fits of B (Eq. 15)
//   wetsweep plot STUDY... [--out DIR]        figures (PNG + CSV), each file named
//   wetsweep series RUN [--steps]             a run's time series (or steps) as CSV
//   wetsweep report STUDY... | --all [--out DIR]  self-contained HTML pages (and an index)
//   wetsweep history RUN [--json]             every attempt of a run
//   wetsweep studies [--json]                 the store's studies with their runs per state
//   wetsweep forget STUDY [--delete-runs]     remove a study (and its run folders)
//   wetsweep archive STUDY... --out FILE      a study, mid-run too, as one file to go on elsewhere
//   wetsweep restore FILE                     an archive into this store (--db, --runs); then resume
// Options: --db PATH (default runs/wetsweep.sqlite; run folders beside it), --jobs N,
// --wetsim PATH, --backend local|slurm, --slurm-KEY VALUE (the study's "slurm" block).
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "archive/archive_command.h"
#include "archive/archive_error.h"
#include "archive/restore_command.h"
#include "cli/usage.h"
#include "common/store_access.h"
#include "contract/exit_codes.h"
#include "driver/driver.h"
#include "driver/driver_lock.h"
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
#include "run_store.h"
#include "study/spec_oracle.h"
#include "study/study_schema.h"

namespace {

// The figure script of an installed wetsweep (PREFIX/bin/wetsweep ->
// PREFIX/share/wetgranular/figures.py), else that of the source tree this one was built from,
// wherever its build folder is (the path is compiled in).
std::string default_figure_script() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = self.parent_path().parent_path() / "share/wetgranular/figures.py";
    if (std::filesystem::exists(installed)) return installed.string();
  }
  return WETGRANULAR_SOURCE_DIR "/studies/figures.py";
}

// A report must reach its reader: stdout on a full disk (or a closed pipe) is an I/O error,
// exit 4, not a silent success with half a table.
int printed(int rc) {
  std::cout.flush();
  if (std::cout) return rc;
  std::cerr << "wetsweep: cannot write the output: " << std::strerror(errno) << "\n";
  return 4;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace wetsweep;
  CLI::App app{"wetsweep: phase-diagram studies of sheared wet granulates"};
  app.require_subcommand(1);
  DriverOptions opt;
  opt.db = "runs/wetsweep.sqlite";
  app.add_option("--db", opt.db, "the SQLite store (its run folders in <store>.runs/ beside it)");
  app.add_option("--runs", opt.runs_folder,
                 "the folder of the run folders, if not <store>.runs/ (on a cluster: the "
                 "shared file system, the store on the driver's local disk); the store keeps it");
  app.add_option("--jobs", opt.jobs, "worker processes (default: the cores this process may use)")
      ->check(CLI::Range(1, 4096));
  app.set_version_flag("--version", wetcli::version_text("wetsweep"),
                       "the version, the git commit and the build type");
  app.add_option("--wetsim", opt.wetsim, "the engine executable (default: beside wetsweep)");
  app.add_option("--backend", opt.backend,
                 "where runs execute: local or slurm (default: where the study ran last; local)")
      ->check(CLI::IsMember({"local", "slurm"}));
  // The study's "slurm" block, key by key, for this launch, resume or sync and the ones after.
  std::map<std::string, std::string> slurm_text;
  std::map<std::string, int> slurm_number;
  for (const char* key : {"partition", "account", "qos", "time", "memory"}) {
    app.add_option(fmt::format("--slurm-{}", key), slurm_text[key],
                   fmt::format("slurm.{} of the study, overridden", key));
  }
  for (const char* key : {"signal_seconds", "throttle"}) {
    std::string flag = key;
    std::replace(flag.begin(), flag.end(), '_', '-');
    app.add_option("--slurm-" + flag, slurm_number[key],
                   fmt::format("slurm.{} of the study, overridden", key));
  }
  int pack_cpus = 0;
  app.add_option("--slurm-pack", pack_cpus,
                 "slurm.pack.cpus of the study, overridden: pack runs into allocations of this "
                 "many CPUs, run by pilots (0: one task per run)")
      ->check(CLI::Range(0, 4096));
  std::vector<std::string> slurm_extra;
  app.add_option("--slurm-extra", slurm_extra,
                 "slurm.extra of the study, overridden (repeat it: --slurm-extra=--exclusive)");
  app.add_flag("--detach", opt.detach,
               "slurm: submit what is ready and return; `wetsweep sync` (e.g. from cron) takes "
               "it from there");
  app.add_option("--notify", opt.notify,
                 "a shell command run when a study finishes, a run fails or nothing ends for "
                 "--notify-stall minutes; the event in WETSWEEP_* variables (default: the "
                 "study's \"notify\" key)");
  app.add_option("--notify-stall", opt.notify_stall_minutes,
                 "minutes without a run ending, while runs run, before a \"stalled\" notice "
                 "(default 60)")
      ->check(CLI::Range(0.001, 1e6));
  app.add_option("--poll-seconds", opt.poll_seconds,
                 "slurm: seconds between looks at the queue while waiting (default 5)")
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--backoff-first", opt.backoff_first_seconds,
                 "slurm: seconds to wait after sbatch or squeue is refused, doubling after each "
                 "refusal in a row (default 30); nothing fails meanwhile")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_option("--backoff-max", opt.backoff_max_seconds,
                 "slurm: the most seconds to wait between tries (default 900)")
      ->check(CLI::Range(0.1, 86400.0));

  auto* launch_cmd = app.add_subcommand("launch", "register a study and run what is not done");
  std::string study_file;
  launch_cmd->add_option("study", study_file, "study definition (JSON)")->required();
  auto* dry_run =
      launch_cmd
          ->add_option("--dry-run", opt.dry_run_speed,
                       "list the runs, what the store has done of them, and the time the rest "
                       "takes at the speed measured on this store's runs (else by a short "
                       "wetsim bench), or at this many particle-steps/s per worker")
          ->expected(0, 1)
          ->default_str("0");
  launch_cmd->add_flag("--register-only", opt.register_only,
                       "register the study's runs in the store and return; `resume` runs them");
  app.add_flag("--retry-failed", opt.retry_failed,
               "start failed runs again from scratch (launch and resume)");
  auto* resume_cmd = app.add_subcommand("resume", "continue every unfinished run");
  std::string study_name;
  resume_cmd->add_option("study", study_name, "only this study");
  auto* sync_cmd = app.add_subcommand(
      "sync", "one pass over the Slurm studies: book ended jobs, ingest, submit what is ready");
  sync_cmd->add_option("study", study_name, "only this study");
  auto* verify_cmd = app.add_subcommand(
      "verify", "check every run folder against the store (checksums, results, specs)");
  verify_cmd->add_option("study", study_name, "only this study");
  auto* status_cmd = app.add_subcommand("status", "states and progress");
  status_cmd->add_option("study", study_name, "only this study");
  StatusOptions status_opt;
  status_cmd->add_flag("--runs", status_opt.list_runs,
                       "list every unfinished run, pending ones too, 100 per page");
  status_cmd->add_option("--page", status_opt.page, "with --runs: which page (from 1)")
      ->check(CLI::Range(1, 100000000));
  auto* results_cmd = app.add_subcommand("results", "critical forces per state point");
  results_cmd->add_option("study", study_name, "the study")->required();
  bool csv = false, as_json = false;
  results_cmd->add_flag("--csv", csv, "CSV of the state points");
  results_cmd->add_flag("--json", as_json, "JSON of state points and runs");
  bool trials_csv = false;
  results_cmd->add_flag("--trials", trials_csv,
                        "CSV of the protocol-I trials, one per row (for wetsweep estimate)");
  bool runs_table = false, with_history = false;
  results_cmd->add_flag("--history", with_history,
                        "with --runs-table --json: each run's attempts (as wetsweep history)");
  results_cmd->add_flag("--runs-table", runs_table,
                        "one row per run (point, seed, outcome, forces, realised phi, dt, "
                        "attempts, wall time): CSV, or JSON with --json; for pandas");
  auto* estimate_cmd = app.add_subcommand(
      "estimate", "the threshold model of F_s over trials files (results --trials), pooled");
  std::vector<std::string> trials_files;
  estimate_cmd->add_option("trials", trials_files, "trials files (CSV)")->required();
  estimate_cmd->add_flag("--json", as_json, "JSON of the points' threshold models");
  auto* collapse_cmd = app.add_subcommand("collapse", "F_s L/(8 eps) against Eq. (15), fits of B");
  std::vector<std::string> collapse_studies;
  collapse_cmd->add_option("studies", collapse_studies, "studies to pool")->required();
  collapse_cmd->add_flag("--csv", csv, "CSV of the points");
  collapse_cmd->add_flag("--json", as_json, "JSON of the points and fits");
  // B's bootstrap over the seeds stands beside the weighted fit by default (issue 34): it shows
  // how far B moves with the packings drawn, whatever the points' intervals say.
  int collapse_bootstrap = 200;
  collapse_cmd
      ->add_option("--bootstrap", collapse_bootstrap,
                   "B also by a bootstrap over each point's seeds, with this many replicates "
                   "(each refits every point's threshold model; 0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  auto* series_cmd =
      app.add_subcommand("series", "a run's time series (or --steps: its forcing steps) as CSV");
  std::string series_run;
  bool series_steps = false;
  series_cmd->add_option("run", series_run, "run id, or its first digits (as status prints them)")
      ->required();
  series_cmd->add_flag("--steps", series_steps, "the forcing steps instead of the time series");
  auto* export_cmd = app.add_subcommand(
      "export",
      "a run's snapshots for OVITO, ParaView, ASE and MDAnalysis and its time series as CSV "
      "(wetsim export of the run's folder; see wetsim export --help)");
  std::string export_run;
  std::vector<std::string> export_formats;
  std::string export_frames, export_time, export_out;
  export_cmd->add_option("run", export_run, "run id, or its first digits")->required();
  export_cmd->add_option("--format", export_formats, "xyz, lammps, vtk, csv or all (repeat it)")
      ->required();
  export_cmd->add_option("--frames", export_frames, "all, I, I:J or I:J:K");
  export_cmd->add_option("--time", export_time, "T0:T1 in tau");
  export_cmd->add_option("--out", export_out, "the folder to write (default: the run's export/)");
  auto* report_cmd = app.add_subcommand(
      "report", "a self-contained HTML page per study (figures beside it); --all: and an index");
  ReportOptions report;
  report.out_dir = "report";
  report_cmd->add_option("studies", report.studies, "studies to report on");
  report_cmd->add_flag("--all", report.all, "every study of the store, and DIR/index.html");
  report_cmd->add_option("--out", report.out_dir, "folder for the pages (default: report)");
  std::string report_script;
  report_cmd->add_option("--script", report_script, "the figure script (as for plot)");
  auto* history_cmd = app.add_subcommand(
      "history", "every attempt of a run: where, when, how it ended, why, the step reached");
  std::string history_run;
  history_cmd->add_option("run", history_run, "run id, or its first digits")->required();
  history_cmd->add_flag("--json", as_json, "JSON");
  auto* studies_cmd = app.add_subcommand("studies", "the store's studies, with their runs per state");
  studies_cmd->add_flag("--json", as_json, "JSON, one object per study");
  auto* forget_cmd = app.add_subcommand(
      "forget", "remove a study from the store (its run folders too with --delete-runs)");
  std::string forget_name;
  bool delete_runs = false;
  forget_cmd->add_option("study", forget_name, "the study")->required();
  forget_cmd->add_flag("--delete-runs", delete_runs,
                       "also delete the run folders of the runs that go (says how many and "
                       "how large first)");
  auto* archive_cmd = app.add_subcommand(
      "archive",
      "one file holding all that studies need to go on elsewhere, mid-run too: their store rows "
      "at one instant, every run folder's files verified, checkpoints of unfinished runs "
      "(zstd tar with a manifest of sizes and SHA-256)");
  ArchiveOptions archive;
  archive_cmd->add_option("studies", archive.studies, "studies to archive")->required();
  archive_cmd->add_option("--out", archive.out, "the archive file to write (replaced if it exists)")
      ->required();
  archive_cmd->add_flag("--without-snapshots", archive.without_snapshots,
                        "leave out the snapshot frames and continuation states of finished runs "
                        "(results, time series and profiles stay; a bisection extension of such a "
                        "run starts from the beginning, to the same bits), for a small archive");
  auto* restore_cmd = app.add_subcommand(
      "restore",
      "an archive's studies into the store (--db) and their run folders under --runs (default: "
      "the store's); every checksum checked before anything is written; then resume goes on");
  RestoreOptions restore;
  restore_cmd->add_option("archive", restore.archive, "the archive file")->required();
  auto* schema_cmd =
      app.add_subcommand("schema", "print the JSON Schema (draft 2020-12) of a study definition");
  auto* plot_cmd = app.add_subcommand("plot", "figures (PNG + CSV) of studies, named as written");
  std::vector<std::string> plot_studies;
  std::string plot_out = "figures", plot_script;
  plot_cmd->add_option("studies", plot_studies, "studies to draw")->required();
  plot_cmd->add_option("--out", plot_out, "folder for the figures (default: figures)");
  plot_cmd->add_option(
      "--script", plot_script,
      "the figure script (default: the installed one, else studies/figures.py of the "
      "source tree wetsweep was built from)");
  auto* pilot_cmd = app.add_subcommand(
      "pilot",
      "inside a packed Slurm allocation (the driver submits it): run ready runs of the pool back "
      "to back on this node's CPUs until none is left or the warning signal comes");
  PilotOptions pilot;
  std::string pilot_pool;
  pilot_cmd->add_option("--pool", pilot_pool, "the pool folder (RUNS/slurm/pool)")->required();
  pilot_cmd->add_option("--cpus", pilot.cpus, "CPUs to run on")->check(CLI::Range(1, 4096));
  pilot_cmd->add_option("--walltime", pilot.walltime_seconds,
                        "the allocation's time limit in seconds (0: none)")
      ->check(CLI::Range(0.0, 1e9));
  pilot_cmd->add_option("--signal-seconds", pilot.signal_seconds,
                        "the warning signal comes this long before the limit")
      ->check(CLI::Range(0.0, 1e9));
  pilot_cmd->add_option("--idle-seconds", pilot.idle_seconds,
                        "how long to wait for work when none can start (default 60)")
      ->check(CLI::Range(0.0, 1e9));
  pilot_cmd->add_flag("--start-late", pilot.start_late,
                      "start a run that will not end before the warning (it checkpoints then)");
  for (auto* sub : {launch_cmd, resume_cmd, sync_cmd, verify_cmd, status_cmd, results_cmd,
                    estimate_cmd, collapse_cmd, plot_cmd, studies_cmd, forget_cmd, series_cmd,
                    export_cmd, report_cmd, history_cmd, pilot_cmd, archive_cmd, restore_cmd}) {
    sub->fallthrough();
  }

  // After the subcommands, so that only the top --help ends with the table.
  app.footer(wetcontract::exit_code_footer(true));
  if (const int rc = wetcli::parse(app, argc, argv, "wetsweep"); rc >= 0) return rc;
  nlohmann::json overrides = nlohmann::json::object();
  for (const auto& [key, value] : slurm_text) {
    if (app.count("--slurm-" + key) > 0) overrides[key] = value;
  }
  for (const auto& [key, value] : slurm_number) {
    std::string flag = key;
    std::replace(flag.begin(), flag.end(), '_', '-');
    if (app.count("--slurm-" + flag) > 0) overrides[key] = value;
  }
  if (!slurm_extra.empty()) overrides["extra"] = slurm_extra;
  if (app.count("--slurm-pack") > 0) {
    overrides["pack"] = pack_cpus > 0 ? nlohmann::json{{"cpus", pack_cpus}} : nlohmann::json();
  }
  opt.slurm_overrides = overrides.dump();
  opt.live = isatty(STDERR_FILENO) != 0;
  opt.dry_run = dry_run->count() > 0;
  try {
    // A report reads the run folders where the store keeps them; --runs elsewhere is refused.
    if (*verify_cmd || *status_cmd || *results_cmd || *collapse_cmd || *plot_cmd || *report_cmd)
      check_runs_folder(opt.db, opt.runs_folder);
    if (*launch_cmd) return launch(study_file, opt);
    if (*pilot_cmd) {
      pilot.pool = pilot_pool;
      return run_pilot(pilot);
    }
    if (*resume_cmd) {
      return resume(study_name.empty() ? std::nullopt : std::optional<std::string>(study_name),
                    opt);
    }
    if (*sync_cmd) {
      return sync(study_name.empty() ? std::nullopt : std::optional<std::string>(study_name), opt);
    }
    if (*verify_cmd) {
      return printed(verify_runs(
          opt.db, study_name.empty() ? std::nullopt : std::optional<std::string>(study_name),
          find_wetsim(opt.wetsim), std::cout));
    }
    if (*status_cmd) {
      status_opt.workers = opt.jobs > 0 ? opt.jobs : WorkerPool::usable_cores();
      return printed(print_status(
          opt.db, study_name.empty() ? std::nullopt : std::optional<std::string>(study_name),
          status_opt, std::cout));
    }
    if (*plot_cmd) {
      if (plot_script.empty()) plot_script = default_figure_script();
      return plot_figures(opt.db, plot_studies, plot_out, plot_script, find_wetsim(opt.wetsim),
                          std::cout);
    }
    if (*collapse_cmd) {
      return printed(print_collapse(opt.db, collapse_studies,
                                    as_json ? Format::kJson : (csv ? Format::kCsv : Format::kTable),
                                    find_wetsim(opt.wetsim), std::cout, collapse_bootstrap));
    }
    if (*studies_cmd) return printed(print_studies(opt.db, as_json, std::cout));
    if (*history_cmd) return printed(print_history(opt.db, history_run, as_json, std::cout));
    if (*report_cmd) {
      if (report.studies.empty() == !report.all) {
        std::cerr << "wetsweep report: name the studies, or give --all\n";
        return 2;
      }
      report.db = opt.db;
      report.wetsim = find_wetsim(opt.wetsim);
      report.figure_script = report_script.empty() ? default_figure_script() : report_script;
      report.workers = opt.jobs > 0 ? opt.jobs : WorkerPool::usable_cores();
      return printed(write_reports(report, std::cout));
    }
    if (*export_cmd) {
      std::vector<std::string> args;
      for (const std::string& f : export_formats) args.insert(args.end(), {"--format", f});
      if (!export_frames.empty()) args.insert(args.end(), {"--frames", export_frames});
      if (!export_time.empty()) args.insert(args.end(), {"--time", export_time});
      if (!export_out.empty()) args.insert(args.end(), {"--out", export_out});
      return export_store_run(opt.db, export_run, args, find_wetsim(opt.wetsim));
    }
    if (*series_cmd) {
      return printed(print_run_series(opt.db, series_run, series_steps, find_wetsim(opt.wetsim),
                                      std::cout));
    }
    if (*forget_cmd) return printed(forget(forget_name, delete_runs, opt, std::cout));
    if (*archive_cmd) {
      if (!opt.runs_folder.empty()) check_runs_folder(opt.db, opt.runs_folder);
      archive.db = opt.db;
      archive.wetsim = find_wetsim(opt.wetsim);
      archive.version = wetcli::version_text("wetsweep");
      return printed(write_archive(archive, std::cout));
    }
    if (*restore_cmd) {
      restore.db = opt.db;
      restore.runs_folder = opt.runs_folder;
      return printed(restore_archive(restore, std::cout));
    }
    if (*schema_cmd) {
      std::cout << study_schema().dump(2) << "\n";
      return printed(0);
    }
    if (*estimate_cmd) {
      return printed(print_estimate(trials_files, as_json ? Format::kJson : Format::kTable,
                                    std::cout, std::cerr));
    }
    if (*results_cmd) {
      return printed(print_results(opt.db, study_name,
                                   runs_table ? (!as_json       ? Format::kRunsCsv
                                                 : with_history ? Format::kRunsHistory
                                                                : Format::kRunsJson)
                                   : trials_csv ? Format::kTrials
                                   : as_json  ? Format::kJson
                                              : (csv ? Format::kCsv : Format::kTable),
                                   find_wetsim(opt.wetsim), std::cout, std::cerr));
    }
  } catch (const ArchiveError& e) {  // an archive damaged, or a file of it not written
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const StudyError& e) {  // bad input: a study, store or run that is not there
    std::cerr << "wetsweep: " << e.what() << "\n";
    return wetcontract::kExitBadInput;
  } catch (const LockError& e) {  // forget while a driver holds the store
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const wetstore::StoreError& e) {
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const std::filesystem::filesystem_error& e) {  // e.g. a figure folder not writable
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  } catch (const std::exception& e) {  // anything else (a damaged stored text): an error, never a crash
    std::cerr << "wetsweep: " << e.what() << "\n";
    return 4;
  }
  return 0;
}
