// The one error a spec can raise: its message names the JSON path, the value and what is
// allowed (or the file and why it cannot be read). wetsim exits 2 on it. Its own header so
// that the field readers (json_fields.h) and the spec reader (spec_json.h) share it without
// either including the other.
#pragma once

#include <stdexcept>

namespace wetsim {

class SpecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wetsim
