// `wetsim run`: one run in its folder (the files and exit codes of contract/). spec.json in, then
// run.h5, checkpoint.bin (+ the previous one) and, last, result.json out. Checkpoints every
// checkpoint.every_seconds of wall time and on SIGINT, SIGTERM or SIGUSR1 (exit 75).
// progress.json (step, simulated time, speed, ETA) is refreshed every few seconds for
// `wetsweep status`; it is advisory and never read back by wetsim.
#pragma once

#include <cstdint>
#include <string>

#include "contract/build_record.h"

namespace wetsim {

struct RunOptions {
  std::uint64_t interrupt_after_steps = 0;  // fault injection: act as if signalled at this step
  bool quiet = false;                       // no progress lines on stderr
  double progress_every = 5;                // seconds between progress.json updates
  // Seconds between progress lines on stderr where it is not a terminal (a terminal's line is
  // redrawn every second); io/progress_line.h.
  double progress_lines_every = 60;
  // A run folder whose run ended with a fixed step of at most half this run's final fixed
  // step (and is otherwise the same spec): go on from its continuation.bin, bit for bit what
  // this longer run gives from the start. If that state is missing or corrupt, start afresh.
  std::string continue_from;
  // Protocol I or II: the folder of prepared packings (prepared_state.h). The run starts from
  // its preparation's packing there if it verifies, else prepares and stores it.
  std::string prepared_dir;
  // The build that runs (version, commit, build type, compiler, flags: what wetsim's main
  // knows from version.h); the run folder adds the pair kernel that ran and the host, and
  // writes it into progress.json and result.json.
  wetcontract::BuildRecord build;
};

// Both return one of contract/exit_codes.h.
int run_new(const std::string& spec_path, const std::string& out_dir, const RunOptions& opt);
int run_resume(const std::string& dir, const RunOptions& opt);

// Installs the SIGINT/SIGTERM/SIGUSR1 handlers that request a checkpoint and exit 75.
void install_checkpoint_signals();

}  // namespace wetsim
