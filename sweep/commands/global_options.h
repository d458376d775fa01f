// The options every wetsweep command takes before its name: the store, the workers, the engine,
// the backend and the study's "slurm" block key by key, the notices and the back-off.
#pragma once

#include <CLI/CLI.hpp>

#include "commands/command.h"

namespace wetsweep {

void add_global_options(CLI::App& app, GlobalOptions& g);
// After parsing: the --slurm-* keys given folded into the driver's overrides, and whether
// stderr is a terminal.
void finish_global_options(const CLI::App& app, GlobalOptions& g);

}  // namespace wetsweep
