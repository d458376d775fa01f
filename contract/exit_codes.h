// wetsim's exit codes and what the driver may conclude from each.
#pragma once

namespace wetcontract {

inline constexpr int kExitOk = 0;            // result.json written
inline constexpr int kExitBadInput = 2;      // the spec (or a file it names) is refused
inline constexpr int kExitUnstable = 3;      // the run went numerically wrong; result.json says why
inline constexpr int kExitIo = 4;            // a file could not be read or written (disk full, ...)
inline constexpr int kExitInterrupted = 75;  // checkpointed on a signal: resume it (EX_TEMPFAIL)

// 2 and 3 come from the spec itself: running it again gives the same, so it is not retried.
inline constexpr bool exit_is_deterministic(int code) {
  return code == kExitBadInput || code == kExitUnstable;
}

}  // namespace wetcontract
