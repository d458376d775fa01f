// Expanding a study into its runs: the product of its factors (an axis, or a zipped group
// whose values go together), each value set at its dotted path in a copy of the base, and
// "bisection.*" axes applied to the run's bisection settings instead of its spec.
#include <fmt/format.h>

#include <regex>
#include <sstream>

#include "study/study.h"
#include "study/study_fields.h"

namespace wetsweep {
namespace {

using nlohmann::json;

constexpr const char* kSeedPath = "preparation.seed";  // a seed is no part of the state point

// One step of a dotted path: "schedule[1]" is the key "schedule", then element 1 of the array
// there (a stage of a staged forcing); the array must already exist in the base.
json* step_into(json* node, const std::string& part, const std::string& dotted) {
  const auto open = part.find('[');
  if (open == std::string::npos || part.back() != ']') {
    if (!node->is_object()) *node = json::object();
    return &(*node)[part];
  }
  const std::string key = part.substr(0, open);
  const std::string digits = part.substr(open + 1, part.size() - open - 2);
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) {
    throw StudyError(fmt::format("{}: '{}' is not an array index", dotted, part));
  }
  const std::size_t k = std::stoul(digits);
  if (!node->is_object() || !node->contains(key) || !(*node)[key].is_array() ||
      (*node)[key].size() <= k) {
    throw StudyError(
        fmt::format("{}: the base has no element {} of an array '{}'", dotted, k, key));
  }
  return &(*node)[key][k];
}

}  // namespace

void set_path(json& j, const std::string& dotted, const json& value) {
  // Keys joined by dots, each maybe indexed: no empty part, no index beyond 9 digits.
  static const std::regex kPath(
      R"(^[A-Za-z_][A-Za-z0-9_]*(\[[0-9]{1,9}\])?(\.[A-Za-z_][A-Za-z0-9_]*(\[[0-9]{1,9}\])?)*$)");
  if (!std::regex_match(dotted, kPath)) {
    throw StudyError(fmt::format(
        "'{:.80}' is not a spec field (dotted keys such as model.phi or forcing.schedule[0].start)",
        dotted));
  }
  json* node = &j;
  std::stringstream ss(dotted);
  std::string part;
  std::vector<std::string> parts;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) node = step_into(node, parts[i], dotted);
  if (parts.back().find('[') != std::string::npos) {
    *step_into(node, parts.back(), dotted) = value;
    return;
  }
  if (!node->is_object()) *node = json::object();
  (*node)[parts.back()] = value;
}

namespace {

// An axis over a bisection setting ("bisection.low", "bisection.max_extensions", ...), in an
// "F_s_bisection" study only: the value is read by the section's own reader against the
// settings as they stand (study_fields.h, visit_bisection), so that it meets the same checks
// and messages as the study's "bisection" keys; the relations between keys are checked once
// the run's axes are all applied (expand, below).
void set_bisection(const Study& s, BisectionSettings& b, const Axis& a, const json& v,
                   std::size_t index) {
  const std::string where = fmt::format("{}[{}]", a.where, index);
  const std::string key = a.path.substr(std::string("bisection.").size());
  if (!s.bisection) {
    throw StudyError(
        fmt::format("study {}: {}: bisection axes need measurement "
                    "\"F_s_bisection\"",
                    s.file, a.where));
  }
  FieldWriter now;
  visit_bisection(now, b, false);
  json section = now.take();
  section[key] = v;
  const FieldReader::Fail fail = [&](const std::string&, const std::string& why) {
    throw StudyError(fmt::format("study {}: {}: {}", s.file, where, why));
  };
  FieldReader fields(section, "bisection", fail);
  visit_bisection(fields, b, false);
  fields.finish();
}

}  // namespace

std::vector<ExpandedRun> expand(const Study& s) {
  std::vector<ExpandedRun> out;
  std::vector<std::size_t> index(s.factors.size(), 0);
  for (;;) {
    ExpandedRun run;
    run.spec = s.base;
    run.point = json::object();
    run.bisection = s.bisection;
    for (std::size_t f = 0; f < s.factors.size(); ++f) {
      for (const Axis& a : s.factors[f]) {
        const json& v = a.values[index[f]];
        if (a.path.rfind("bisection.", 0) == 0) {
          set_bisection(s, *run.bisection, a, v, index[f]);
          run.origin.emplace_back(&a, index[f]);
          continue;
        }
        try {
          set_path(run.spec, a.path, v);
        } catch (const StudyError& e) {
          throw StudyError(fmt::format("study {}: {}: {}", s.file, a.where, e.what()));
        }
        if (a.path != kSeedPath) run.point[a.path] = v;
        run.origin.emplace_back(&a, index[f]);
      }
    }
    if (run.bisection && run.bisection->duration <= 0) {  // the L-dependent default
      const json* L = run.spec.contains("model") && run.spec["model"].is_object() &&
                              run.spec["model"].contains("L")
                          ? &run.spec["model"]["L"]
                          : nullptr;
      if (!L || !L->is_number()) {
        throw StudyError(fmt::format(
            "study {}: bisection.duration: not given, and its default (max(1000, {} L) tau) "
            "needs model.L in base or an axis at {}",
            s.file, kTrialTauPerL, show_value(run.point)));
      }
      run.bisection->duration = default_trial_duration(L->get<double>());
    }
    if (run.bisection) {
      if (const auto p = bisection_relation_problem(*run.bisection)) {
        throw StudyError(fmt::format("study {}: bisection.{}: {} at {}", s.file, p->first,
                                     p->second, show_value(run.point)));
      }
    }
    out.push_back(std::move(run));
    // Odometer over the factors, the last one fastest.
    std::size_t f = s.factors.size();
    while (f > 0) {
      --f;
      if (++index[f] < s.factors[f].front().values.size()) break;
      index[f] = 0;
      if (f == 0) return out;
    }
    if (s.factors.empty()) return out;
  }
}

}  // namespace wetsweep
