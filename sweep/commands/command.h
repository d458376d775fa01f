// One command of `wetsweep`: its subcommand (with its options, registered beside its handler in
// the room's *_commands.cpp) and what running it does. The table of them all is
// command_table.h; the options every command shares are GlobalOptions.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "driver/driver_options.h"

namespace wetsweep {

// The options before the command (--db, --jobs, --backend, --slurm-*, ...), and what main knows.
struct GlobalOptions {
  DriverOptions driver;
  std::string figure_script;  // the default figure script (installed, else the source tree's)
  // The study's "slurm" block, key by key, from the command line (folded into driver).
  std::map<std::string, std::string> slurm_text;
  std::map<std::string, int> slurm_number;
  int pack_cpus = 0;
  std::vector<std::string> slurm_extra;
  CLI::Option* dry_run = nullptr;  // launch's --dry-run, whose presence alone means "list"
};

struct Command {
  CLI::App* sub = nullptr;
  std::function<int()> run;
  // A report that reads the run folders where the store keeps them: --runs elsewhere is refused.
  bool reads_runs = false;
};

// A report must reach its reader: stdout on a full disk (or a closed pipe) is an I/O error,
// exit 4, not a silent success with half a table.
int printed(int rc);

// Each room's commands, registered in the order `wetsweep --help` lists them.
std::vector<Command> driver_commands(CLI::App& app, GlobalOptions& g);   // launch .. sync
std::vector<Command> report_commands(CLI::App& app, GlobalOptions& g);   // verify .. forget
std::vector<Command> archive_commands(CLI::App& app, GlobalOptions& g);  // archive, restore
std::vector<Command> tail_commands(CLI::App& app, GlobalOptions& g);     // schema, plot, pilot

}  // namespace wetsweep
