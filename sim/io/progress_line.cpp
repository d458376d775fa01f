#include "io/progress_line.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace wetsim {
namespace {

std::string duration_text(double seconds) {
  if (!(seconds >= 0)) return "unknown";
  if (seconds < 60) return fmt::format("{:.0f}s", seconds);
  if (seconds < 3600) return fmt::format("{:.0f}m", seconds / 60);
  return fmt::format("{:.1f}h", seconds / 3600);
}

}  // namespace

ProgressLine::ProgressLine(double every, bool quiet)
    : quiet_(quiet), terminal_(::isatty(STDERR_FILENO) == 1), every_(every) {}

std::string ProgressLine::text(const Engine& e, std::uint64_t first_step, double session_seconds,
                               double dvy) {
  const State& s = e.state();
  const double rate =
      session_seconds > 0 ? static_cast<double>(s.step - first_step) / session_seconds : 0.0;
  const std::uint64_t planned = e.planned_steps();
  const double left = planned > s.step ? static_cast<double>(planned - s.step) : 0.0;
  std::string where;
  if (s.phase == Phase::kForcing || s.phase == Phase::kDone) {
    where = fmt::format("forcing step {}/{}, t = {:.1f} tau, F_e = {:.6g}, Delta v_y = {:.3g}",
                        s.forcing_index + 1, e.plan().size(),
                        static_cast<double>(s.step - s.forcing_start) * e.dt(),
                        e.environment().F_e, dvy);
  } else {
    where = fmt::format("{}, step {}", phase_names(s.phase).doing, s.step);
  }
  if (!(rate > 0)) return fmt::format("wetsim: {} (measuring the speed)", where);
  return fmt::format("wetsim: {}, {:.3g} particle-steps/s, at most {} to go", where,
                     rate * static_cast<double>(s.size()), duration_text(left / rate));
}

void ProgressLine::update(const Engine& e, std::uint64_t first_step, double session_seconds) {
  if (quiet_) return;
  const auto& rows = e.state().pending.series;
  if (!rows.empty()) dvy_ = rows.back().dvy;
  const auto now = std::chrono::steady_clock::now();
  const double period = terminal_ ? 1.0 : every_;
  if (started_ && std::chrono::duration<double>(now - last_).count() < period) return;
  started_ = true;
  last_ = now;
  const std::string line = text(e, first_step, session_seconds, dvy_);
  if (terminal_) {
    std::cerr << "\r\033[K" << line << std::flush;
    drawn_ = true;
  } else {
    std::cerr << line << "\n";
  }
}

void ProgressLine::clear() {
  if (drawn_) std::cerr << "\r\033[K" << std::flush;
  drawn_ = false;
}

}  // namespace wetsim
