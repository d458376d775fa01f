// wetsim's commands as one table, in the order `wetsim --help` lists them, and how the chosen
// one is run: the errors every command may meet turned into its exit code and one line on
// stderr (a bad spec: 2; a checkpoint, file or run.h5 that cannot be read or written: 4).
#pragma once

#include <CLI/CLI.hpp>
#include <vector>

#include "commands/command.h"

namespace wetsim {

std::vector<Command> command_table(CLI::App& app);

int run_chosen(const std::vector<Command>& table);

}  // namespace wetsim
