#include "neighbours/full_list.h"

#include <algorithm>

namespace wetsim {

void FullNeighbourList::sync(const NeighbourList& half) {
  if (built_from_ == half.generation() && !row_start_.empty()) return;
  static const std::uint32_t kNoRows[1] = {0};  // a list never built: no rows
  const std::uint32_t* hs = half.row_start().empty() ? kNoRows : half.row_start().data();
  const std::int32_t* hp = half.partner().data();
  const std::uint8_t* hk = half.kind().data();
  const std::uint8_t* hb = half.bridge().data();
  const std::size_t n = half.row_start().empty() ? 0 : half.row_start().size() - 1;
  // Row i: the rows j < i that list i (lower part), then row i of the half list (upper part).
  fill_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = hs[i]; k < hs[i + 1]; ++k) ++fill_[hp[k] + 1];
  }
  row_start_.resize(n + 1);
  upper_start_.resize(n);
  row_start_[0] = 0;
  for (std::size_t i = 0; i < n; ++i) {
    upper_start_[i] = row_start_[i] + fill_[i + 1];
    row_start_[i + 1] = upper_start_[i] + (hs[i + 1] - hs[i]);
  }
  size_ = row_start_[n];
  partner_.assign(size_ + kTailPad, 0);
  kind_.assign(size_ + kTailPad, 0);
  bridge_.assign(size_ + kTailPad, 0);
  half_slot_.assign(size_ + kTailPad, 0);
  std::copy(row_start_.begin(), row_start_.end() - 1, fill_.begin());  // lower cursors
  // Rows j ascending, so each row's lower part comes out ascending.
  for (std::size_t j = 0; j < n; ++j) {
    std::uint32_t up = upper_start_[j];
    for (std::uint32_t k = hs[j]; k < hs[j + 1]; ++k, ++up) {
      const std::int32_t i = hp[k];
      const std::uint32_t lo = fill_[i]++;
      partner_[lo] = static_cast<std::int32_t>(j);
      partner_[up] = i;
      kind_[lo] = kind_[up] = hk[k];
      bridge_[lo] = bridge_[up] = hb[k];
      half_slot_[lo] = half_slot_[up] = k;
    }
  }
  built_from_ = half.generation();
}

}  // namespace wetsim
