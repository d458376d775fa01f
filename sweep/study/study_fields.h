// The study's settings sections ("bisection", "design", "branches") described once, by
// `visit_*` templates below, and walked by two visitors: FieldReader validates and fills the
// settings (each error "study FILE: section.key: why"), FieldSchema emits the section's JSON
// Schema for `wetsweep schema` (study_schema.h). So the reference cannot say other than what
// the reader accepts. Checks that relate several keys stay in the reader (study.cpp).
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "contract/nearest_word.h"
#include "study/study_messages.h"
#include "study/study_settings.h"

namespace wetsweep {

struct FieldDoc {
  std::string_view text;
  std::string_view unit = "";
};

// "missing", and where the object has a key near the missing one, the typo it probably is:
// a misspelt required key would otherwise be reported only as missing (and never reach the
// unknown-key check that names the key meant).
inline std::string missing(const nlohmann::json& obj, std::string_view key) {
  std::vector<std::string> present;
  if (obj.is_object()) {
    for (auto it = obj.begin(); it != obj.end(); ++it) present.push_back(it.key());
  }
  const std::string near = wetcontract::nearest_word(key, present);
  return near.empty() ? "missing"
                      : fmt::format("missing; the study has \"{}\": is that \"{}\" misspelt?",
                                    near, key);
}

class FieldReader {
 public:
  using Fail = std::function<void(const std::string& path, const std::string& why)>;
  FieldReader(const nlohmann::json& obj, std::string path, Fail fail)
      : obj_(obj), path_(std::move(path)), fail_(std::move(fail)) {
    if (!obj_.is_object()) fail_(path_, "wrong type (allowed: object)");
  }

  // A number > 0; `required`: no default.
  void positive(const char* key, double& x, bool required, const FieldDoc& = {}) {
    known_.emplace_back(key);
    if (!obj_.contains(key)) {
      if (required) fail_(at(key), missing(obj_, key));
      return;
    }
    const nlohmann::json& v = obj_[key];
    if (!v.is_number() || !(v.get<double>() > 0)) {
      fail_(at(key), fmt::format("must be a number > 0 (got {})", show_value(v)));
    }
    x = v.get<double>();
  }
  void non_negative(const char* key, double& x, const FieldDoc& = {}) {
    known_.emplace_back(key);
    if (!obj_.contains(key)) return;
    const nlohmann::json& v = obj_[key];
    if (!v.is_number() || v.get<double>() < 0) {
      fail_(at(key), fmt::format("must be a number >= 0 (got {})", show_value(v)));
    }
    x = v.get<double>();
  }
  // An integer from lo to hi (hi absent: no upper bound).
  template <class Int>
  void integer(const char* key, Int& x, long long lo, std::optional<long long> hi,
               const FieldDoc& = {}) {
    known_.emplace_back(key);
    if (!obj_.contains(key)) return;
    const nlohmann::json& v = obj_[key];
    if (!v.is_number_integer() || v.get<long long>() < lo || (hi && v.get<long long>() > *hi)) {
      fail_(at(key),
            hi ? fmt::format("must be an integer from {} to {} (got {})", lo, *hi, show_value(v))
               : fmt::format("must be an integer >= {} (got {})", lo, show_value(v)));
    }
    x = static_cast<Int>(v.get<long long>());
  }
  // A JSON object, kept as it is (a spec fragment that wetsim judges).
  void object(const char* key, nlohmann::json& x, const FieldDoc& doc = {}) {
    known_.emplace_back(key);
    if (!obj_.contains(key)) fail_(at(key), fmt::format("{} ({})", missing(obj_, key), doc.text));
    if (!obj_[key].is_object()) fail_(at(key), fmt::format("not an object ({})", doc.text));
    x = obj_[key];
  }
  // Rejects the keys nobody asked for, listing those allowed (sorted).
  void finish() const {
    std::vector<std::string> allowed = known_;
    std::sort(allowed.begin(), allowed.end());
    for (const auto& [k, v] : obj_.items()) {
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
        fail_(at(k), unknown_key(k, allowed));
      }
    }
  }

 private:
  std::string at(std::string_view key) const { return fmt::format("{}.{}", path_, key); }
  const nlohmann::json& obj_;
  std::string path_;
  Fail fail_;
  std::vector<std::string> known_;
};

class FieldSchema {
 public:
  void positive(const char* key, double& x, bool required, const FieldDoc& doc = {}) {
    nlohmann::json p = {{"type", "number"}, {"exclusiveMinimum", 0}};
    put(key, std::move(p), required || !(x > 0) ? nlohmann::json() : nlohmann::json(x), doc,
        required);
  }
  void non_negative(const char* key, double& x, const FieldDoc& doc = {}) {
    put(key, {{"type", "number"}, {"minimum", 0}}, x, doc, false);
  }
  template <class Int>
  void integer(const char* key, Int& x, long long lo, std::optional<long long> hi,
               const FieldDoc& doc = {}) {
    nlohmann::json p = {{"type", "integer"}, {"minimum", lo}};
    if (hi) p["maximum"] = *hi;
    put(key, std::move(p), x >= lo ? nlohmann::json(x) : nlohmann::json(), doc, false);
  }
  void object(const char* key, nlohmann::json& /*x*/, const FieldDoc& doc = {}) {
    put(key, {{"type", "object"}}, nlohmann::json(), doc, true);
  }
  void finish() const {}

  nlohmann::json schema(std::string_view description) const {
    nlohmann::json o = {{"type", "object"},
                        {"description", std::string(description)},
                        {"properties", properties_},
                        {"additionalProperties", false}};
    if (!required_.empty()) o["required"] = required_;
    return o;
  }

 private:
  void put(const char* key, nlohmann::json p, const nlohmann::json& fallback, const FieldDoc& doc,
           bool required) {
    p["description"] = std::string(doc.text);
    if (!doc.unit.empty()) p["unit"] = std::string(doc.unit);
    if (!fallback.is_null()) p["default"] = fallback;
    if (required) required_.push_back(key);
    properties_[key] = std::move(p);
  }
  nlohmann::json properties_ = nlohmann::json::object();
  nlohmann::json required_ = nlohmann::json::array();
};

// The settings a section holds now, as the JSON the reader would take back (a value the reader
// would refuse can only be a "not given" mark, such as a duration of 0 or trials_per_round 0,
// and is left out): what an axis over one key is read against, so that an axis value is
// checked by the same reader and messages as the section's own keys.
class FieldWriter {
 public:
  void positive(const char* key, double& x, bool, const FieldDoc& = {}) {
    if (x > 0) j_[key] = x;
  }
  void non_negative(const char* key, double& x, const FieldDoc& = {}) {
    if (x >= 0) j_[key] = x;
  }
  template <class Int>
  void integer(const char* key, Int& x, long long lo, std::optional<long long> hi,
               const FieldDoc& = {}) {
    if (x >= lo && (!hi || x <= *hi)) j_[key] = x;
  }
  void object(const char* key, nlohmann::json& x, const FieldDoc& = {}) { j_[key] = x; }
  nlohmann::json take() { return std::move(j_); }

 private:
  nlohmann::json j_ = nlohmann::json::object();
};

// ---- The sections, described once ----

// "bisection": the trials of F_s_bisection, and of F_s_design (which chooses its own forces,
// rounds and seeds, so it takes only the trials' keys).
template <class V>
void visit_bisection(V& v, BisectionSettings& x, bool design) {
  v.positive("low", x.low, true, {"Lower end of the first bracket: where F_s is expected.", "F_c"});
  v.positive("high", x.high, true, {"Upper end of the first bracket (above low).", "F_c"});
  if (!design) {
    v.positive("tolerance", x.tolerance, true,
               {"A chain closes when its bracket is no wider than this.", "F_c"});
  }
  v.positive(
      "duration", x.duration, false,
      {"Length of each trial; a fluid one runs it all. Default: max(1000, 25 L) tau.", "tau"});
  v.positive("arrested_time", x.arrested_time, false,
             {"A trial stops early once arrested this long (below duration).", "tau"});
  if (!design) {
    v.integer("trials_per_round", x.trials_per_round, 1, 8,
              {"Trials per round and chain; default: from the workers at launch (1 to 4)."});
    v.integer("max_rounds", x.max_rounds, 2, 100,
              {"Rounds before a chain that finds no bracket fails."});
    v.integer("max_extensions", x.max_extensions, 0, 10,
              {"Times a fluid trial below an arrested one is extended (its duration doubled) "
               "before the chain is called non-monotone."});
    v.integer("confirm_extensions", x.confirm_extensions, 0, 10,
              {"Extensions of the bracket's fluid end before a chain closes (at most "
               "max_extensions)."});
  }
}

// What relates several bracket settings, which no schema says: the key at fault and why, or
// nothing. Checked where the section is read and again on each run once its axes are applied.
inline std::optional<std::pair<std::string, std::string>> bisection_relation_problem(
    const BisectionSettings& x) {
  if (!(x.high > x.low)) return {{"high", fmt::format("must exceed low = {} (got {})", x.low, x.high)}};
  // Without a duration, each L gets default_trial_duration(L), at least 1000 tau.
  const double shortest = x.duration > 0 ? x.duration : default_trial_duration(0);
  if (x.arrested_time >= shortest)
    return {{"arrested_time",
             fmt::format("must be below duration = {} (got {})", shortest, x.arrested_time)}};
  if (x.confirm_extensions > x.max_extensions)
    return {{"confirm_extensions", fmt::format("must not exceed max_extensions = {} (got {})",
                                               x.max_extensions, x.confirm_extensions)}};
  return std::nullopt;
}

template <class V>
void visit_design(V& v, DesignOptions& d) {
  v.positive("target", d.target, false,
             {"The design fixes its number of trials for F_s's 95 % half-interval to be this fraction "
              "of F_s (below 1)."});
  v.positive("budget_tau", d.budget_tau, false,
             {"Worker-tau per state point; absent: no limit.", "tau"});
  v.integer("min_seeds", d.min_seeds, 2, 1000,
            {"Packings (one trial each) at least before the design may stop."});
}

template <class V>
void visit_branches(V& v, BranchSettings& x) {
  v.integer("count", x.count, 1, 1000, {"Branches per parent run."});
  v.non_negative("velocity_noise", x.velocity_noise,
                 {"Standard deviation of the velocities each branch adds to its snapshot.",
                  "(R_s + R_l) / tau"});
  v.integer("snapshot_frame", x.snapshot_frame, -1, std::nullopt,
            {"The parent's frame the branches start from; -1 is the last."});
  v.object("forcing", x.forcing, {"the branches' ramp up: a run spec's forcing object"});
}

}  // namespace wetsweep
