// wetsim's exit codes and what the driver may conclude from each.
#pragma once

#include <string>
#include <string_view>

namespace wetcontract {

inline constexpr int kExitOk = 0;            // result.json written
inline constexpr int kExitBadInput = 2;      // the spec (or a file it names) is refused
inline constexpr int kExitUnstable = 3;      // the run went numerically wrong; result.json says why
inline constexpr int kExitIo = 4;            // a file could not be read or written (disk full, ...)
inline constexpr int kExitInterrupted = 75;  // checkpointed on a signal: resume it (EX_TEMPFAIL)

inline constexpr int kExitSomeRunsFailed = 1;  // wetsweep: some runs of the study failed

// The one table of exit codes of both tools, for their --help and the generated reference.
struct ExitCodeMeaning {
  int code;
  const char* wetsim;    // what wetsim means by it ("" = never)
  const char* wetsweep;  // what wetsweep means by it
};
inline constexpr ExitCodeMeaning kExitCodeTable[] = {
    {kExitOk, "result.json written", "every run done (slurm --detach: submitted)"},
    {kExitSomeRunsFailed, "", "some runs failed (results names them)"},
    {kExitBadInput,
     "the spec, a file it names or the command line is refused (the message names the field or "
     "word, and the nearest valid one)",
     "bad input: a study, key, command or option (named, with the nearest valid one), or a "
     "store, study or run folder that is not there"},
    {kExitUnstable, "the run went numerically wrong; result.json says why", ""},
    {kExitIo, "a file could not be read or written (disk full, ...)",
     "a store, file or batch-system error"},
    {kExitInterrupted, "checkpointed on a signal: resume it", "interrupted: wetsweep resume"},
};

// The table as --help's footer: "Exit codes:" and one line per code that this tool uses.
inline std::string exit_code_footer(bool for_wetsweep) {
  std::string out = "Exit codes:\n";
  for (const ExitCodeMeaning& e : kExitCodeTable) {
    const std::string_view what = for_wetsweep ? e.wetsweep : e.wetsim;
    if (what.empty()) continue;
    out += "  " + std::to_string(e.code) + (e.code < 10 ? "   " : "  ") + std::string(what) + "\n";
  }
  return out;
}

// 2 and 3 come from the spec itself: running it again gives the same, so it is not retried.
inline constexpr bool exit_is_deterministic(int code) {
  return code == kExitBadInput || code == kExitUnstable;
}

}  // namespace wetcontract
