#include "study/study_messages.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "contract/nearest_word.h"

namespace wetsweep {

std::string unknown_key(const std::string& key, const std::vector<std::string>& allowed) {
  return fmt::format("unknown key{} (allowed: {})", wetcontract::did_you_mean(key, allowed),
                     fmt::join(allowed, ", "));
}

std::string show_value(const nlohmann::json& v) {
  std::string s = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

}  // namespace wetsweep
