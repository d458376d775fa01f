// Prepare once per seed: the packing a protocol-I or II run has at the end of its preparation
// depends on its model, numerics, guards, preparation and output sections only, never on its
// forcing, so every trial of one seed can start from one stored copy. The copy has the
// checkpoint layout (checkpoint.h), stamped with the hash of the spec without its forcing and
// checkpoint sections; starting from it is bit for bit what preparing afresh gives, since a
// checkpoint restores the exact state. Missing or damaged, the run prepares afresh and
// writes it (tmp, fsync, rename: concurrent writers of one preparation write the same bytes).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "io/checkpoint.h"
#include "spec/run_spec.h"

namespace wetsim {

bool preparation_is_shared(const RunSpec& spec);  // protocol I or II
std::uint64_t preparation_hash(const RunSpec& spec);
std::string prepared_file_name(const RunSpec& spec);  // <16 hex digits>.prepared.bin

// The stored packing of this spec's preparation in `dir`; nullopt (and *why) if there is none
// or it fails verification.
std::optional<LoadedCheckpoint> read_prepared(const std::string& dir, const RunSpec& spec,
                                              std::string* why);
// Stores it (throws CheckpointError on an I/O failure).
void write_prepared(const std::string& dir, const RunSpec& spec, const State& s);

}  // namespace wetsim
