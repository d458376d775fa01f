#include "spec/json_fields.h"

#include <fmt/format.h>

#include <algorithm>

#include "contract/nearest_word.h"
#include "spec/spec_error.h"

namespace wetsim {

using nlohmann::json;

std::string show(const json& v) {
  // dump() would print a non-finite double (possible only in a json built in code) as null.
  if (v.is_number_float() && !std::isfinite(v.get<double>())) {
    return fmt::format("{}", v.get<double>());
  }
  std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  constexpr std::size_t kMax = 60;
  if (s.size() > kMax) s = s.substr(0, kMax) + "...";
  return s;
}

void fail_text(std::string_view path, std::string_view reason, std::string_view got,
               std::string_view allowed) {
  std::string msg = fmt::format("spec: {}: {}", path.empty() ? "(root)" : path, reason);
  if (!got.empty() || !allowed.empty()) {
    msg += " (";
    if (!got.empty()) msg += fmt::format("got {}", got);
    if (!got.empty() && !allowed.empty()) msg += "; ";
    if (!allowed.empty()) msg += fmt::format("allowed: {}", allowed);
    msg += ")";
  }
  throw SpecError(msg);
}

void fail(std::string_view path, std::string_view reason, const json* got,
          std::string_view allowed) {
  fail_text(path, reason, got == nullptr ? std::string() : show(*got), allowed);
}

void fail(std::string_view path, std::string_view reason, double got, std::string_view allowed) {
  fail_text(path, reason, fmt::format("{}", got), allowed);
}

std::string join(Choices choices) {
  std::string s;
  for (std::string_view c : choices) s += (s.empty() ? "" : ", ") + std::string(c);
  return s;
}

std::string Range::describe(std::string_view name) const {
  if (hi == std::numeric_limits<double>::infinity()) {
    return fmt::format("number {} {}", lo_open ? ">" : ">=", lo);
  }
  return fmt::format("{} {} {} {} {}", lo, lo_open ? "<" : "<=", name, hi_open ? "<" : "<=", hi);
}

// ---- Reader ----

Reader::Reader(const json& obj, std::string path) : obj_(obj), path_(std::move(path)) {
  if (!obj_.is_object()) fail(path_, "wrong type", &obj_, "object");
}

std::string Reader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

const json* Reader::take(std::string_view key) {
  known_.emplace_back(key);
  const auto it = obj_.find(std::string(key));
  return it == obj_.end() ? nullptr : &*it;
}

const json* Reader::peek(std::string_view key) const {
  const auto it = obj_.find(std::string(key));
  return it == obj_.end() ? nullptr : &*it;
}

void Reader::number(std::string_view key, double& out, const Range& r, const Doc&) {
  number(key, out, r.describe(key), [&r](double x) { return r.contains(x); });
}

void Reader::number_of(std::string_view key, double& out, std::span<const double> values,
                       const Doc&) {
  std::string allowed;
  for (double v : values) allowed += fmt::format("{}{}", allowed.empty() ? "" : " or ", v);
  number(key, out, allowed, [values](double x) {
    for (double v : values) {
      if (x == v) return true;
    }
    return false;
  });
}

void Reader::boolean(std::string_view key, bool& out, const Doc&) {
  const json* v = take(key);
  if (v == nullptr) return;
  if (!v->is_boolean()) fail(key_path(key), "wrong type", v, "true or false");
  out = v->get<bool>();
}

void Reader::choice(std::string_view key, std::string& out, Choices choices, const Doc&) {
  const json* v = take(key);
  if (v == nullptr) return;
  if (!v->is_string()) fail(key_path(key), "wrong type", v, join(choices));
  const auto& s = v->get_ref<const std::string&>();
  for (std::string_view c : choices) {
    if (s == c) {
      out = s;
      return;
    }
  }
  fail(key_path(key), "unknown value", v, join(choices));
}

void Reader::text(std::string_view key, std::string& out, std::string_view allowed, const Doc&) {
  const json* v = take(key);
  if (v == nullptr) return;
  if (!v->is_string()) fail(key_path(key), "wrong type", v, allowed);
  out = v->get<std::string>();
}

void Reader::fail_missing(std::string_view key, std::string_view allowed) const {
  // A required key that is absent is often a misspelt one present: name that one.
  std::vector<std::string> unknown;
  for (const auto& [k, value] : obj_.items()) {
    if (std::find(known_.begin(), known_.end(), k) == known_.end() && k != key) unknown.push_back(k);
  }
  const std::string typo = wetcontract::nearest_word(key, unknown);
  if (!typo.empty())
    fail(key_path(typo), fmt::format("unknown key; did you mean {}?", key), nullptr, "");
  fail(key_path(key), "missing", nullptr, allowed);
}

void Reader::finish() const {
  for (const auto& [key, value] : obj_.items()) {
    bool known = false;
    for (const std::string& k : known_) known = known || k == key;
    if (!known) {
      std::string allowed;
      for (const std::string& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
      fail(key_path(key), "unknown key" + wetcontract::did_you_mean(key, known_), nullptr, allowed);
    }
  }
}

// ---- Writer ----

void Writer::number(std::string_view key, double& x, const Range& /*r*/, const Doc&) {
  out_[std::string(key)] = x;
}

void Writer::number_of(std::string_view key, double& x, std::span<const double> /*values*/,
                       const Doc&) {
  out_[std::string(key)] = x;
}

void Writer::boolean(std::string_view key, bool& b, const Doc&) { out_[std::string(key)] = b; }

void Writer::choice(std::string_view key, std::string& s, Choices /*choices*/, const Doc&) {
  out_[std::string(key)] = s;
}

void Writer::text(std::string_view key, std::string& s, std::string_view /*allowed*/, const Doc&) {
  out_[std::string(key)] = s;
}

}  // namespace wetsim
