// The run's progress on stderr from its first second, beside progress.json (which the driver
// reads): on a terminal one line redrawn every second; elsewhere (a worker log, a batch job's
// output) one line every `every` seconds. The line says the phase, t and F_e in the forcing, the
// latest Delta v_y, the speed and the most time left.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "engine/engine.h"

namespace wetsim {

class ProgressLine {
 public:
  // every: seconds between lines where stderr is not a terminal; quiet: no lines at all.
  ProgressLine(double every, bool quiet);
  // Draws the line if its time has come: `first_step` is where this session began.
  void update(const Engine& e, std::uint64_t first_step, double session_seconds);
  // Clears a redrawn line before another message, so that it stands on a line of its own.
  void clear();

  // The line itself (no newline), for the test.
  static std::string text(const Engine& e, std::uint64_t first_step, double session_seconds,
                          double dvy);

 private:
  bool quiet_, terminal_;
  double every_;
  bool drawn_ = false, started_ = false;
  double dvy_ = 0;  // the latest Delta v_y seen (the series buffer empties at each checkpoint)
  std::chrono::steady_clock::time_point last_;
};

}  // namespace wetsim
