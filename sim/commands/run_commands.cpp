// `wetsim run`: a new run from a spec, or a run folder resumed (io/run_folder.h).
#include <iostream>
#include <memory>
#include <string>

#include "cli/usage.h"
#include "commands/command.h"
#include "contract/exit_codes.h"
#include "io/run_folder.h"

namespace wetsim {

namespace {

struct RunArguments {
  std::string spec, out, resume;
  RunOptions options;
};

Command run_command(CLI::App& app) {
  auto* run = app.add_subcommand("run", "run a spec into a folder, or resume a folder");
  auto a = std::make_shared<RunArguments>();
  RunOptions& ropt = a->options;
  ropt.build = wetcli::this_build();
  run->add_option("spec", a->spec, "run specification (JSON)");
  run->add_option("--out", a->out, "run folder to create");
  run->add_option("--resume", a->resume, "run folder to continue from its last checkpoint");
  run->add_option("--interrupt-after-steps", ropt.interrupt_after_steps,
                  "fault injection for tests: checkpoint and exit 75 at this step");
  run->add_flag("--quiet", ropt.quiet, "no progress lines");
  run->add_option("--continue-from", ropt.continue_from,
                  "a run folder whose final fixed step this run lengthens (at least doubles): "
                  "go on from its continuation.bin");
  run->add_option("--prepared-dir", ropt.prepared_dir,
                  "folder of prepared packings shared by runs of one preparation (protocol I "
                  "or II): start from this spec's if it is there, else prepare and store it");
  run->add_option("--progress-every", ropt.progress_every,
                  "seconds between updates of DIR/progress.json (default 5)");
  run->add_option("--progress", ropt.progress_lines_every,
                  "seconds between progress lines on stderr when it is not a terminal (default "
                  "60; a terminal's line is redrawn every second)");
  return {run, [a] {
            using wetcontract::kExitBadInput;
            install_checkpoint_signals();
            if (!a->resume.empty()) {
              if (!a->spec.empty() || !a->out.empty()) {
                std::cerr << "wetsim run: --resume DIR takes no spec and no --out\n";
                return kExitBadInput;
              }
              return run_resume(a->resume, a->options);
            }
            if (a->spec.empty() || a->out.empty()) {
              std::cerr << "wetsim run: give SPEC.json --out DIR, or --resume DIR\n";
              return kExitBadInput;
            }
            return run_new(a->spec, a->out, a->options);
          }};
}

}  // namespace

std::vector<Command> run_commands(CLI::App& app) { return {run_command(app)}; }

}  // namespace wetsim
