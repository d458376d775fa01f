// How deep a JSON text nests, counted before it is parsed. The parser itself is iterative, so
// a value nested a million deep parses, but copying or printing it recurses once per level and
// runs out of stack (AddressSanitizer showed it at 5000 levels). No spec or study needs more
// than a handful, so wetsim and wetsweep refuse text nested deeper than kMaxJsonDepth.
#pragma once

#include <string_view>

namespace wetcontract {

inline constexpr int kMaxJsonDepth = 64;

// The deepest nesting of [ and { outside strings (a malformed text counts as far as it goes).
inline int json_nesting_depth(std::string_view text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > deepest) deepest = depth;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

}  // namespace wetcontract
