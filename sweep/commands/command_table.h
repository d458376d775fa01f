// wetsweep's commands as one table, in the order `wetsweep --help` lists them, and how one is
// run: the errors every command may meet turned into its exit code and one line on stderr.
#pragma once

#include <CLI/CLI.hpp>
#include <vector>

#include "commands/command.h"

namespace wetsweep {

std::vector<Command> command_table(CLI::App& app, GlobalOptions& g);

// Runs the command the command line chose: 0 .. 4 as the exit-code table says (an archive
// damaged, a lock held, a store or file that cannot be read or written: 4; bad input: 2).
int run_chosen(const std::vector<Command>& table, const GlobalOptions& g);

}  // namespace wetsweep
