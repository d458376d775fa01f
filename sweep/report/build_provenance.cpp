#include "report/build_provenance.h"

#include <fmt/format.h>

#include <map>
#include <nlohmann/json.hpp>

namespace wetsweep {

std::optional<wetcontract::BuildRecord> parse_build(const std::string& json_text) {
  if (json_text.empty()) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
  if (!j.is_object()) return std::nullopt;
  try {
    return wetcontract::read_document<wetcontract::BuildRecord>(j, "build");
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<wetcontract::BuildRecord> result_build(const std::string& result_json) {
  const nlohmann::json j = nlohmann::json::parse(result_json, nullptr, false);
  if (!j.is_object() || !j.contains("build") || !j["build"].is_object()) return std::nullopt;
  return parse_build(j["build"].dump());
}

std::string build_cell(const std::optional<wetcontract::BuildRecord>& b) {
  if (!b) return "-";
  return b->commit.substr(0, std::min<std::size_t>(b->commit.size(), 12)) + " " + b->pair_kernel;
}

std::string builds_note(const std::vector<std::optional<wetcontract::BuildRecord>>& builds) {
  std::map<std::string, int> by_build;
  int unrecorded = 0;
  for (const auto& b : builds) {
    if (b) ++by_build[b->build_label()];
    else ++unrecorded;
  }
  if (by_build.size() + (unrecorded > 0) <= 1) return "";
  std::string s = fmt::format("the {} runs were made by {} builds:", builds.size(),
                              by_build.size() + (unrecorded > 0));
  const char* sep = " ";
  for (const auto& [label, n] : by_build) {
    s += fmt::format("{}{} ({} run{})", sep, label, n, n == 1 ? "" : "s");
    sep = "; ";
  }
  if (unrecorded > 0)
    s += fmt::format("{}a build not recorded ({} run{}, written before builds were recorded)", sep,
                     unrecorded, unrecorded == 1 ? "" : "s");
  return s;
}

}  // namespace wetsweep
