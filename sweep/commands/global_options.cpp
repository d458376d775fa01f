#include "commands/global_options.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "cli/usage.h"

namespace wetsweep {

namespace {

std::string flag_of(std::string key) {
  std::replace(key.begin(), key.end(), '_', '-');
  return "--slurm-" + key;
}

}  // namespace

void add_global_options(CLI::App& app, GlobalOptions& g) {
  DriverOptions& opt = g.driver;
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
  for (const char* key : {"partition", "account", "qos", "time", "memory"}) {
    app.add_option(flag_of(key), g.slurm_text[key],
                   fmt::format("slurm.{} of the study, overridden", key));
  }
  for (const char* key : {"signal_seconds", "throttle"}) {
    app.add_option(flag_of(key), g.slurm_number[key],
                   fmt::format("slurm.{} of the study, overridden", key));
  }
  app.add_option("--slurm-pack", g.pack_cpus,
                 "slurm.pack.cpus of the study, overridden: pack runs into allocations of this "
                 "many CPUs, run by pilots (0: one task per run)")
      ->check(CLI::Range(0, 4096));
  app.add_option("--slurm-extra", g.slurm_extra,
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
  app.add_flag("--retry-failed", opt.retry_failed,
               "start failed runs again from scratch (launch and resume)");
}

void finish_global_options(const CLI::App& app, GlobalOptions& g) {
  nlohmann::json overrides = nlohmann::json::object();
  for (const auto& [key, value] : g.slurm_text) {
    if (app.count(flag_of(key)) > 0) overrides[key] = value;
  }
  for (const auto& [key, value] : g.slurm_number) {
    if (app.count(flag_of(key)) > 0) overrides[key] = value;
  }
  if (!g.slurm_extra.empty()) overrides["extra"] = g.slurm_extra;
  if (app.count("--slurm-pack") > 0) {
    overrides["pack"] = g.pack_cpus > 0 ? nlohmann::json{{"cpus", g.pack_cpus}} : nlohmann::json();
  }
  g.driver.slurm_overrides = overrides.dump();
  g.driver.live = isatty(STDERR_FILENO) != 0;
  g.driver.dry_run = g.dry_run && g.dry_run->count() > 0;
}

}  // namespace wetsweep
