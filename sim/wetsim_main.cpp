// wetsim: runs ONE simulation of a sheared wet granulate (docs/architecture.md).
//   wetsim run SPEC.json --out DIR     a new run
//   wetsim run --resume DIR            continue from DIR's newest valid checkpoint
//   wetsim inspect DIR|FILE            verify checksums, print a summary
//   wetsim spec SPEC.json | --batch    canonical spec, hash (the run id), disks, planned steps
//   wetsim spec --schema               the JSON Schema of a spec
//   wetsim formats                     the JSON Schemas of the run-folder documents
//   wetsim series DIR [--steps]        the time series (or forcing steps) as CSV
//   wetsim export DIR --format F       snapshots as extended XYZ, LAMMPS dump, VTK; series CSV
//   wetsim strip RUN.h5 --out FILE     a copy of run.h5 without its snapshot frames
//   wetsim bench                       particle-steps per second
//   wetsim bench checkpoint            checkpoint write time against run.h5 size
//   wetsim bench floor                 the pair law's arithmetic alone, per pair and lane group
#include <CLI/CLI.hpp>

#include "cli/usage.h"
#include "commands/command_table.h"
#include "contract/exit_codes.h"
#include "tools/build_info.h"

// The table of commands (sim/commands/: each with its options beside what it does), then the
// one the command line chose.
int main(int argc, char** argv) {
  using namespace wetsim;
  CLI::App app{
      "wetsim: one run of sheared bidisperse wet disks (capillary bridges, cosine "
      "body force)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", wetcli::version_text("wetsim", kernels_text()),
                       "the version, the git commit, the build type and this CPU's pair kernels");
  const std::vector<Command> commands = command_table(app);
  // After the subcommands, so that only the top --help ends with the table.
  app.footer(wetcontract::exit_code_footer(false));
  if (const int rc = wetcli::parse(app, argc, argv, "wetsim"); rc >= 0) return rc;
  return run_chosen(commands);
}
