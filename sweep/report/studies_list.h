// `wetsweep studies [--json]`: the studies of a store, each with its measurement, backend,
// state points and runs per state.
#pragma once

#include <ostream>
#include <string>

namespace wetsweep {

int print_studies(const std::string& db, bool as_json, std::ostream& out);

}  // namespace wetsweep
