// The commands that run studies: launch, resume and sync (the driver, sweep/driver/driver.h).
#include <memory>
#include <optional>

#include "commands/command.h"
#include "driver/driver.h"

namespace wetsweep {

namespace {

std::optional<std::string> only(const std::string& study) {
  return study.empty() ? std::nullopt : std::optional<std::string>(study);
}

Command launch_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand("launch", "register a study and run what is not done");
  auto file = std::make_shared<std::string>();
  sub->add_option("study", *file, "study definition (JSON)")->required();
  g.dry_run = sub->add_option("--dry-run", g.driver.dry_run_speed,
                              "list the runs, what the store has done of them, and the time the "
                              "rest takes at the speed measured on this store's runs (else by a "
                              "short wetsim bench), or at this many particle-steps/s per worker")
                  ->expected(0, 1)
                  ->default_str("0");
  sub->add_flag("--register-only", g.driver.register_only,
                "register the study's runs in the store and return; `resume` runs them");
  return {sub, [file, &g] { return launch(*file, g.driver); }};
}

Command resume_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand("resume", "continue every unfinished run");
  auto study = std::make_shared<std::string>();
  sub->add_option("study", *study, "only this study");
  return {sub, [study, &g] { return resume(only(*study), g.driver); }};
}

Command sync_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "sync", "one pass over the Slurm studies: book ended jobs, ingest, submit what is ready");
  auto study = std::make_shared<std::string>();
  sub->add_option("study", *study, "only this study");
  return {sub, [study, &g] { return sync(only(*study), g.driver); }};
}

}  // namespace

std::vector<Command> driver_commands(CLI::App& app, GlobalOptions& g) {
  return {launch_command(app, g), resume_command(app, g), sync_command(app, g)};
}

}  // namespace wetsweep
