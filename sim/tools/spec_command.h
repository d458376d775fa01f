// `wetsim spec`: the canonical form of run specifications, for people and for the driver.
// The driver (wetsweep) never links the engine: it learns run ids, disk counts and planned
// steps by piping its expanded specs through `wetsim spec --batch`.
#pragma once

#include <iosfwd>
#include <string>

namespace wetsim {

// Prints the canonical spec of one file and its hash; returns the exit code.
int print_spec(const std::string& path);

// One JSON spec per input line; one JSON object per output line, in order:
//   {"hash": "...", "spec": {canonical}, "n_disks": N, "dt": dt, "planned_steps": S}
// or {"error": "spec: <path>: <reason> ..."} for a spec that does not validate.
int spec_batch(std::istream& in, std::ostream& out);

}  // namespace wetsim
