// The commands that move a study (sweep/archive): archive and restore.
#include <iostream>
#include <memory>

#include "archive/archive_command.h"
#include "archive/restore_command.h"
#include "cli/usage.h"
#include "commands/command.h"
#include "common/store_access.h"
#include "study/spec_oracle.h"

namespace wetsweep {

namespace {

Command archive_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "archive",
      "one file holding all that studies need to go on elsewhere, mid-run too: their store rows "
      "at one instant, every run folder's files verified, checkpoints of unfinished runs "
      "(zstd tar with a manifest of sizes and SHA-256)");
  auto archive = std::make_shared<ArchiveOptions>();
  sub->add_option("studies", archive->studies, "studies to archive")->required();
  sub->add_option("--out", archive->out, "the archive file to write (replaced if it exists)")
      ->required();
  sub->add_flag("--without-snapshots", archive->without_snapshots,
                "leave out the snapshot frames and continuation states of finished runs "
                "(results, time series and profiles stay; a bisection extension of such a "
                "run starts from the beginning, to the same bits), for a small archive");
  return {sub, [archive, &g] {
            if (!g.driver.runs_folder.empty()) check_runs_folder(g.driver.db, g.driver.runs_folder);
            archive->db = g.driver.db;
            archive->wetsim = find_wetsim(g.driver.wetsim);
            archive->version = wetcli::version_text("wetsweep");
            return printed(write_archive(*archive, std::cout));
          }};
}

Command restore_command(CLI::App& app, GlobalOptions& g) {
  auto* sub = app.add_subcommand(
      "restore",
      "an archive's studies into the store (--db) and their run folders under --runs (default: "
      "the store's); every checksum checked before anything is written; then resume goes on");
  auto restore = std::make_shared<RestoreOptions>();
  sub->add_option("archive", restore->archive, "the archive file")->required();
  return {sub, [restore, &g] {
            restore->db = g.driver.db;
            restore->runs_folder = g.driver.runs_folder;
            return printed(restore_archive(*restore, std::cout));
          }};
}

}  // namespace

std::vector<Command> archive_commands(CLI::App& app, GlobalOptions& g) {
  return {archive_command(app, g), restore_command(app, g)};
}

}  // namespace wetsweep
