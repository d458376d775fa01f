// Binary checkpoints: the header of the worker contract (contract/checkpoint_header.h), the
// payload (the whole State) and a u64 FNV-1a checksum of all bytes before it. Written to
// checkpoint.new.bin, fsynced, the current checkpoint.bin renamed to checkpoint.prev.bin, the
// new one renamed into place and the folder fsynced: a crash at any instant leaves at least
// one valid checkpoint. Loading verifies everything and names the
// file and the reason when it refuses one; the previous checkpoint is tried next.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "state/state.h"

namespace wetsim {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LoadedCheckpoint {
  State state;  // with an empty neighbour list: rebuild it with ForceField::restore_list
  std::vector<IdPair> bridges;
  std::string file;
  std::uint64_t spec_hash = 0;
  std::uint32_t version = 0;
};

// Writes DIR/checkpoint.bin as described (throws CheckpointError on an I/O failure).
void write_checkpoint(const std::string& dir, const State& s, std::uint64_t spec_hash);

// Writes DIR/NAME alone (tmp, fsync, rename; no rotation), e.g. the continuation state (the
// state of a run whose last step is a fixed force, just before that step's verdict: a longer
// trial, --continue-from, goes on from it). Same layout as a checkpoint.
void write_state_file(const std::string& dir, const char* name, const State& s,
                      std::uint64_t spec_hash);

// Reads and verifies one file; expected_hash = 0 accepts any spec (for `wetsim inspect`).
LoadedCheckpoint read_checkpoint(const std::string& path, std::uint64_t expected_hash);

// The newest valid checkpoint of DIR; each refused file's reason is appended to `refused`.
LoadedCheckpoint load_latest_checkpoint(const std::string& dir, std::uint64_t expected_hash,
                                        std::vector<std::string>& refused);

}  // namespace wetsim
