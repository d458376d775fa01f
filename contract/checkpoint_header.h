// The fixed-size header at the start of every checkpoint file (checkpoint*.bin,
// continuation.bin), in the byte order of the machine that wrote it:
//   "WETSIMCK" | u32 format version | u32 byte-order mark | u64 spec hash | u64 step |
//   u64 payload size
// followed by the payload (the whole State, sim/io/checkpoint.cpp) and a u64 FNV-1a checksum
// of every byte before it. The driver reads only this header (the step a run has reached);
// wetsim verifies the whole file before it trusts any of it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>

namespace wetcontract {

// 2: the time step is stored; 3: 64-bit image counters, the early stop's sliding window, step
// summaries with the arrest time. wetsim reads 2 and 3 and writes 3.
inline constexpr std::uint32_t kCheckpointVersion = 3;
inline constexpr std::uint32_t kOldestCheckpointVersion = 2;

inline constexpr std::array<char, 8> kCheckpointMagic = {'W', 'E', 'T', 'S', 'I', 'M', 'C', 'K'};
inline constexpr std::uint32_t kByteOrderMark = 0x01020304;

struct CheckpointHeader {
  std::uint32_t version = kCheckpointVersion;
  std::uint32_t byte_order = kByteOrderMark;
  std::uint64_t spec_hash = 0;
  std::uint64_t step = 0;
  std::uint64_t payload_size = 0;
};

inline constexpr std::size_t kCheckpointHeaderBytes = 8 + 4 + 4 + 8 + 8 + 8;

// The fields after the magic, in file order: the one description the writer and the reader
// both walk (H is CheckpointHeader or const CheckpointHeader).
template <class H, class F>
void visit_checkpoint_header(H& h, F&& field) {
  field(h.version);
  field(h.byte_order);
  field(h.spec_hash);
  field(h.step);
  field(h.payload_size);
}

inline std::array<unsigned char, kCheckpointHeaderBytes> encode_checkpoint_header(
    const CheckpointHeader& h) {
  std::array<unsigned char, kCheckpointHeaderBytes> out{};
  std::memcpy(out.data(), kCheckpointMagic.data(), kCheckpointMagic.size());
  std::size_t at = kCheckpointMagic.size();
  visit_checkpoint_header(h, [&](const auto& v) {
    std::memcpy(out.data() + at, &v, sizeof v);
    at += sizeof v;
  });
  return out;
}

inline bool has_checkpoint_magic(const unsigned char* bytes, std::size_t size) {
  return size >= kCheckpointMagic.size() &&
         std::memcmp(bytes, kCheckpointMagic.data(), kCheckpointMagic.size()) == 0;
}

// The header's fields, or nothing when the bytes are too few or lack the magic. Checks
// nothing else: the caller decides what a version or byte order it cannot read means.
inline std::optional<CheckpointHeader> decode_checkpoint_header(const unsigned char* bytes,
                                                                std::size_t size) {
  if (size < kCheckpointHeaderBytes || !has_checkpoint_magic(bytes, size)) return std::nullopt;
  CheckpointHeader h;
  std::size_t at = kCheckpointMagic.size();
  visit_checkpoint_header(h, [&](auto& v) {
    std::memcpy(&v, bytes + at, sizeof v);
    at += sizeof v;
  });
  return h;
}

}  // namespace wetcontract
