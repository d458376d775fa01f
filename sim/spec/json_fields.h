// Typed, path-tracking reading of JSON objects, and the canonical writer, for the run spec.
// A Reader reads the fields of one object by key (numbers with ranges, integers, booleans,
// choices, strings), remembers each key it was asked for and rejects the others. Every error
// is a SpecError (spec_error.h) reading
//   "spec: <path>: <reason> (got <value>; allowed: <what>)"
// where <path> is the JSON path of the field. A Writer walks the same field descriptions and
// emits every field, so that reading and writing cannot drift apart.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wetsim {

using Choices = std::span<const std::string_view>;

// A JSON value as it appears in a message; long arrays or objects are cut short so that one
// bad field does not flood the terminal. Invalid UTF-8 is replaced rather than thrown about.
std::string show(const nlohmann::json& v);

// Every validation error goes through here, so they all read
// "spec: <path>: <reason> (got <value>; allowed: <what>)"; either part in brackets may be empty.
// Throws SpecError.
[[noreturn]] void fail_text(std::string_view path, std::string_view reason, std::string_view got,
                            std::string_view allowed);
// `got` may be nullptr (no value to show).
[[noreturn]] void fail(std::string_view path, std::string_view reason, const nlohmann::json* got,
                       std::string_view allowed);
// For checks across fields, which see the parsed double rather than the JSON text.
[[noreturn]] void fail(std::string_view path, std::string_view reason, double got,
                       std::string_view allowed);

// "a, b, c"
std::string join(Choices choices);

// An interval with open or closed ends; infinite ends mean "no bound".
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  bool lo_open = false;
  double hi = std::numeric_limits<double>::infinity();
  bool hi_open = false;

  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  // "number > 0" for one-sided ranges, "0 < phi < 0.9" for two-sided ones.
  std::string describe(std::string_view name) const;
};

constexpr Range positive() { return {0, true}; }
constexpr Range non_negative() { return {0, false}; }

// What a field means and its unit, for the JSON Schema and the reference generated from it
// (schema_writer.h); the Reader and the Writer ignore it.
struct Doc {
  std::string_view text;
  std::string_view unit = "";
};

// Reads the fields of one JSON object: typed, range-checked, with defaults left in place for
// absent keys. Remembers every key asked for, so that finish() can reject the rest by name
// and list what would have been accepted. `obj` must outlive the Reader.
class Reader {
 public:
  Reader(const nlohmann::json& obj, std::string path);

  const std::string& path() const { return path_; }
  std::string key_path(std::string_view key) const;

  // Marks `key` as known; the value, or nullptr when absent.
  const nlohmann::json* take(std::string_view key);
  const nlohmann::json* peek(std::string_view key) const;

  template <class Ok>
  void number(std::string_view key, double& out, std::string_view allowed, Ok ok, const Doc& = {}) {
    const nlohmann::json* v = take(key);
    if (v == nullptr) {
      // Only stage durations have no valid default: say that they must be given.
      if (!ok(out)) fail_missing(key, allowed);
      return;
    }
    if (!v->is_number()) fail(key_path(key), "wrong type", v, allowed);
    const double x = v->get<double>();
    if (!std::isfinite(x)) fail(key_path(key), "not finite", v, allowed);
    if (!ok(x)) fail(key_path(key), "out of range", v, allowed);
    out = x == 0 ? 0.0 : x;  // -0.0 would canonicalise differently from 0.0
  }
  void number(std::string_view key, double& out, const Range& r, const Doc& = {});
  // One of a few values (the repulsion exponents the force law is compiled for).
  void number_of(std::string_view key, double& out, std::span<const double> values,
                 const Doc& = {});

  // Integers must be JSON integers: 2.0 is refused because a seed that came out of float
  // arithmetic is a bug upstream, and 2 and 2.0 would otherwise hash differently.
  template <class Int>
  void integer(std::string_view key, Int& out, Int lo, std::string_view allowed, const Doc& = {}) {
    const nlohmann::json* v = take(key);
    if (v == nullptr) return;
    if (v->is_number_float()) fail(key_path(key), "must be an integer", v, allowed);
    if (!v->is_number_integer()) fail(key_path(key), "wrong type", v, allowed);
    Int x{};
    bool fits = false;
    if (v->is_number_unsigned()) {
      const auto u = v->get<std::uint64_t>();
      fits = std::in_range<Int>(u);
      x = static_cast<Int>(u);
    } else {
      const auto s = v->get<std::int64_t>();
      fits = std::in_range<Int>(s);
      x = static_cast<Int>(s);
    }
    if (!fits || x < lo) fail(key_path(key), "out of range", v, allowed);
    out = x;
  }

  void boolean(std::string_view key, bool& out, const Doc& = {});
  void choice(std::string_view key, std::string& out, Choices choices, const Doc& = {});
  void text(std::string_view key, std::string& out, std::string_view allowed, const Doc& = {});

  // Rejects keys nobody asked for; a typo must not silently run with a default.
  void finish() const;

 private:
  [[noreturn]] void fail_missing(std::string_view key, std::string_view allowed) const;
  const nlohmann::json& obj_;
  std::string path_;
  std::vector<std::string> known_;
};

// Walks the same descriptions as Reader but writes every field. Doubles are stored as
// number_float whatever their value, so 18 and 18.0 in the input canonicalise identically.
class Writer {
 public:
  nlohmann::json& out() { return out_; }
  template <class Ok>
  void number(std::string_view key, double& x, std::string_view /*allowed*/, Ok /*ok*/,
              const Doc& = {}) {
    out_[std::string(key)] = x;
  }
  void number(std::string_view key, double& x, const Range& r, const Doc& = {});
  void number_of(std::string_view key, double& x, std::span<const double> values, const Doc& = {});
  template <class Int>
  void integer(std::string_view key, Int& x, Int /*lo*/, std::string_view /*allowed*/,
               const Doc& = {}) {
    out_[std::string(key)] = x;
  }
  void boolean(std::string_view key, bool& b, const Doc& = {});
  void choice(std::string_view key, std::string& s, Choices choices, const Doc& = {});
  void text(std::string_view key, std::string& s, std::string_view allowed, const Doc& = {});

 private:
  nlohmann::json out_ = nlohmann::json::object();
};

}  // namespace wetsim
