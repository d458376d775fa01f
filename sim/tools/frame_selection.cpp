#include "tools/frame_selection.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace wetsim {
namespace {

std::vector<std::string> parts(const std::string& s) {
  std::vector<std::string> out(1);
  for (const char c : s) {
    if (c == ':') {
      out.emplace_back();
    } else {
      out.back().push_back(c);
    }
  }
  return out;
}

std::optional<std::int64_t> integer(const std::string& s, const std::string& spec) {
  if (s.empty()) return std::nullopt;
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) {
    throw std::invalid_argument(
        fmt::format("--frames {}: '{}' is not an integer (allowed: all, I, I:J or I:J:K)", spec, s));
  }
  return v;
}

std::optional<double> number(const std::string& s, const std::string& spec) {
  if (s.empty()) return std::nullopt;
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(
      fmt::format("--time {}: '{}' is not a time (allowed: T0:T1, T0: or :T1, in tau)", spec, s));
}

}  // namespace

std::vector<std::int64_t> select_frames(const std::string& spec, std::int64_t count) {
  if (count == 0) throw std::invalid_argument("the run has no snapshot frames");
  std::vector<std::int64_t> out;
  if (spec == "all" || spec.empty()) {
    for (std::int64_t i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  const auto p = parts(spec);
  if (p.size() > 3) {
    throw std::invalid_argument(fmt::format("--frames {}: allowed: all, I, I:J or I:J:K", spec));
  }
  auto resolve = [&](std::int64_t v) { return v < 0 ? v + count : v; };
  if (p.size() == 1) {
    const std::int64_t i = resolve(*integer(p[0], spec));
    if (i < 0 || i >= count) {
      throw std::invalid_argument(
          fmt::format("--frames {}: no such frame (the run has {}: 0 to {})", spec, count, count - 1));
    }
    return {i};
  }
  const std::int64_t step = p.size() == 3 ? integer(p[2], spec).value_or(1) : 1;
  if (step <= 0) throw std::invalid_argument(fmt::format("--frames {}: the step must be > 0", spec));
  const std::int64_t from =
      std::clamp<std::int64_t>(resolve(integer(p[0], spec).value_or(0)), 0, count);
  const std::int64_t to =
      std::clamp<std::int64_t>(resolve(integer(p[1], spec).value_or(count)), 0, count);
  for (std::int64_t i = from; i < to; i += step) out.push_back(i);
  if (out.empty()) {
    throw std::invalid_argument(
        fmt::format("--frames {}: names no frame (the run has {}: 0 to {})", spec, count, count - 1));
  }
  return out;
}

std::vector<std::int64_t> select_times(const std::string& spec, const std::vector<double>& times) {
  if (times.empty()) throw std::invalid_argument("the run has no snapshot frames");
  const auto p = parts(spec);
  if (p.size() != 2) {
    throw std::invalid_argument(fmt::format("--time {}: allowed: T0:T1, T0: or :T1, in tau", spec));
  }
  const double lo = number(p[0], spec).value_or(-INFINITY), hi = number(p[1], spec).value_or(INFINITY);
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (times[i] >= lo && times[i] <= hi) out.push_back(static_cast<std::int64_t>(i));
  }
  if (out.empty()) {
    throw std::invalid_argument(fmt::format("--time {}: names no frame (frames from t = {} to {})",
                                            spec, times.front(), times.back()));
  }
  return out;
}

}  // namespace wetsim
