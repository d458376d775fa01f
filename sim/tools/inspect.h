// `wetsim inspect DIR|FILE`: verifies checksums and prints a state summary.
#pragma once

#include <string>

namespace wetsim {

// Returns 0 if everything inspected is valid, 4 if a file is corrupt or unreadable.
int inspect(const std::string& path);

}  // namespace wetsim
