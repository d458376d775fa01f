#include "common/run_label.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "contract/result_document.h"

namespace wetsweep {

std::string run_label(const wetstore::RunRecord& r) {
  std::string s = fmt::format("phi {} eps {} L {} seed {}", r.state_point.phi,
                              r.state_point.epsilon, r.state_point.L, r.seed);
  // The point's other axes (a study's label: "forcing.F_e": 0.01, ...), short names.
  const auto point = nlohmann::json::parse(r.point_json, nullptr, false);
  if (point.is_object()) {
    for (const auto& [key, value] : point.items()) {
      if (key == "model.phi" || key == "model.epsilon" || key == "model.L") continue;
      const std::string name = key.substr(key.rfind('.') == std::string::npos ? 0 : key.rfind('.') + 1);
      s += fmt::format(" {} {}", name, value.dump());
    }
  }
  return s + fmt::format(" ({})", r.run_id.substr(0, 8));
}

std::string outcome_label(const wetstore::RunResult& r) {
  try {
    return wetcontract::describe_outcome(
        wetcontract::read_result(nlohmann::json::parse(r.result_json), "the stored result.json"));
  } catch (const std::exception&) {
    return "";
  }
}

}  // namespace wetsweep
