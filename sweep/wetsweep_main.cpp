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
#include <CLI/CLI.hpp>
#include <filesystem>

#include "cli/usage.h"
#include "commands/command_table.h"
#include "commands/global_options.h"
#include "contract/exit_codes.h"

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

}  // namespace

// The options every command takes, then the table of commands (sweep/commands/: each with its
// options beside what it does), then the one the command line chose.
int main(int argc, char** argv) {
  using namespace wetsweep;
  CLI::App app{"wetsweep: phase-diagram studies of sheared wet granulates"};
  app.require_subcommand(1);
  GlobalOptions g;
  g.figure_script = default_figure_script();
  add_global_options(app, g);
  const std::vector<Command> commands = command_table(app, g);
  // The options before the command may come after it too, except for schema, which takes none.
  for (const Command& c : commands) {
    if (c.sub->get_name() != "schema") c.sub->fallthrough();
  }
  // After the subcommands, so that only the top --help ends with the table.
  app.footer(wetcontract::exit_code_footer(true));
  if (const int rc = wetcli::parse(app, argc, argv, "wetsweep"); rc >= 0) return rc;
  finish_global_options(app, g);
  return run_chosen(commands, g);
}
