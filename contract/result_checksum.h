// result.json carries its own checksum, so that a flipped byte is found even where the JSON
// still parses (a digit of F_s): "checksum" is the 64-bit FNV-1a, in hex, of the file's JSON
// without that member, dumped compactly (nlohmann orders the keys and prints every double so
// that it reads back to the same bits, so the dump of a parsed file is the dump written).
// wetsim writes it; the driver checks it before ingesting and before reporting a result.
#pragma once

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>

#include "contract/fnv_hash.h"

namespace wetcontract {

inline constexpr const char* kResultChecksumKey = "checksum";

inline std::string result_checksum(nlohmann::json j) {
  j.erase(kResultChecksumKey);
  return fmt::format("{:016x}", fnv1a(j.dump()));
}

// "" if `j` verifies; else what is wrong. A file without the member does not verify: nothing
// vouches for it (result.json files from before checksums, or edited by hand, are named by
// `wetsim inspect` and `wetsweep verify`).
inline std::string result_checksum_problem(const nlohmann::json& j) {
  if (!j.is_object()) return "not a JSON object";
  const auto it = j.find(kResultChecksumKey);
  if (it == j.end()) return "no checksum: not a result.json as wetsim writes it";
  if (!it->is_string()) return "its checksum is not a string";
  const std::string want = result_checksum(j);
  if (it->get<std::string>() != want)
    return fmt::format("checksum mismatch (the file says {}, its content gives {})",
                       it->get<std::string>(), want);
  return "";
}

}  // namespace wetcontract
