// The half list (neighbour_list.h) turned into a full one for the row-parallel pair kernel
// (forces/full_pair_kernel.h): row i holds every partner j != i, those below i first, then
// those above, each part ascending. With both copies of a pair in the list each row sums only
// its own disk's force (no Newton's-third-law scatter), so rows are independent: they vectorise
// across a row's entries and split over threads without per-thread force arrays.
//
// Derived state, never checkpointed: it is rebuilt from the half list whenever that list is
// rebuilt or its bridges are set (generation()). Each copy of a pair carries its own bridge
// flag; both copies see the same r^2 bit for bit (x_j - x_i is -(x_i - x_j) exactly, minimum
// image included), so they make the same decision and the flags stay equal. The upper copy
// (j > i) also writes its decision back into the half list, which stays the record a
// checkpoint and the next rebuild read.
#pragma once

#include <cstdint>
#include <vector>

#include "neighbours/neighbour_list.h"

namespace wetsim {

class FullNeighbourList {
 public:
  // Rebuilds from `half` if it changed since the last call.
  void sync(const NeighbourList& half);

  std::size_t rows() const { return row_end_.size(); }
  // Row i is [row_start()[i], row_end()[i]); its first partner above i is at upper_start()[i].
  // Rows start at multiples of kGroup: a lane group never reaches into another row, whose
  // flags another thread may be writing.
  const std::uint32_t* row_start() const { return row_start_.data(); }
  const std::uint32_t* row_end() const { return row_end_.data(); }
  const std::uint32_t* upper_start() const { return upper_start_.data(); }
  const std::int32_t* partner() const { return partner_.data(); }
  const std::uint8_t* kind() const { return kind_.data(); }
  std::uint8_t* bridge() { return bridge_.data(); }
  const std::uint32_t* half_slot() const { return half_slot_.data(); }  // the pair in `half`
  std::size_t size() const { return size_; }  // entries, padding not counted

  // The widest lane group of a kernel: rows are padded to a multiple of it, and a group may
  // read its padding (masked lanes, never used).
  static constexpr std::uint32_t kGroup = 8;

 private:
  std::uint64_t built_from_ = 0;  // generation of the half list this was built from
  std::size_t size_ = 0;
  std::vector<std::uint32_t> row_start_, row_end_, upper_start_, half_slot_, fill_;
  std::vector<std::int32_t> partner_;
  std::vector<std::uint8_t> kind_, bridge_;
};

}  // namespace wetsim
