// `wetsim inspect DIR|FILE`: verifies checksums and prints a state summary.
#pragma once

#include <string>

namespace wetsim {

// Returns 0 if everything inspected is valid, 4 if a file is corrupt or unreadable or, for a
// run folder, if it is not a complete run (spec.json, run.h5 and a verified result.json of
// that spec). `partial`: a folder of a run that has not ended passes if what it holds verifies.
int inspect(const std::string& path, bool partial = false);

}  // namespace wetsim
