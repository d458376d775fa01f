// One command of `wetsim`: its subcommand (with its options, registered beside its handler in
// one of the *_commands.cpp files here) and what running it does. The table of them all, and
// the errors every command may meet, are command_table.h.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace wetsim {

struct Command {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};

// The commands of each file, registered in the order `wetsim --help` lists them.
std::vector<Command> run_commands(CLI::App& app);       // run
std::vector<Command> document_commands(CLI::App& app);  // inspect, spec, series, export, strip, formats
std::vector<Command> bench_commands(CLI::App& app);     // bench and its accuracy, checkpoint, floor

// A document printed on stdout must reach its reader: on a full disk (or a closed pipe) an I/O
// error, exit 4, naming what could not be written, not a silent success.
int printed(const char* command, const char* what);

}  // namespace wetsim
