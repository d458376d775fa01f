#include "neighbours/full_list.h"

#include <algorithm>

namespace wetsim {

void FullNeighbourList::sync(const NeighbourList& half) {
  if (built_from_ == half.generation() && !row_end_.empty()) return;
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
  row_start_.resize(n);
  row_end_.resize(n);
  upper_start_.resize(n);
  std::uint32_t next = 0;
  size_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t count = fill_[i + 1] + (hs[i + 1] - hs[i]);
    row_start_[i] = next;
    upper_start_[i] = next + fill_[i + 1];
    row_end_[i] = next + count;
    next += (count + kGroup - 1) / kGroup * kGroup;
    size_ += count;
  }
  // Padding entries: partner 0, kind 0, no bridge; a kernel's masks never let them count.
  partner_.assign(next, 0);
  kind_.assign(next, 0);
  bridge_.assign(next, 0);
  half_slot_.assign(next, 0);
  std::copy(row_start_.begin(), row_start_.end(), fill_.begin());  // lower cursors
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
