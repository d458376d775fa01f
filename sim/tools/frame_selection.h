// Which snapshot frames `wetsim export` writes: by index (--frames all | I | I:J | I:J:K, as
// Python slices: J excluded, negative counts from the end) or by time (--time T0:T1, both
// ends included, either may be left out). A selection that names no frame, or a malformed one,
// throws std::invalid_argument naming the option and the reason.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wetsim {

std::vector<std::int64_t> select_frames(const std::string& frames, std::int64_t count);
std::vector<std::int64_t> select_times(const std::string& range, const std::vector<double>& times);

}  // namespace wetsim
