#include "neighbour_list.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wetsim {

void NeighbourList::rebuild(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<std::uint8_t>& species, const Box& box,
                            const DiskSpecies& sp, bool carry) {
  const int n = static_cast<int>(x.size());
  const int nc = static_cast<int>(std::floor(box.L() / sp.max_list_cut()));
  if (nc < 3) {
    throw std::runtime_error("neighbour list: box of side " + std::to_string(box.L()) +
                             " is smaller than three list cutoffs");
  }
  const double inv_cell = nc / box.L();
  cell_head_.assign(static_cast<std::size_t>(nc) * nc, -1);
  cell_next_.assign(n, -1);
  auto cell_of = [&](double v) { return std::min(static_cast<int>(v * inv_cell), nc - 1); };
  // Insert in reverse so that each cell's chain runs in increasing index order.
  for (int i = n - 1; i >= 0; --i) {
    const int c = cell_of(y[i]) * nc + cell_of(x[i]);
    cell_next_[i] = cell_head_[c];
    cell_head_[c] = i;
  }

  std::vector<std::uint32_t> old_start;
  std::vector<std::int32_t> old_partner;
  std::vector<std::uint8_t> old_bridge;
  if (carry) {
    old_start.swap(row_start_);
    old_partner.swap(partner_);
    old_bridge.swap(bridge_);
  }
  row_start_.assign(n + 1, 0);
  partner_.clear();
  kind_.clear();

  for (int i = 0; i < n; ++i) {
    const std::size_t row_begin = partner_.size();
    const int cx = cell_of(x[i]), cy = cell_of(y[i]);
    for (int oy = -1; oy <= 1; ++oy) {
      const int yc = (cy + oy + nc) % nc;
      for (int ox = -1; ox <= 1; ++ox) {
        const int xc = (cx + ox + nc) % nc;
        for (int j = cell_head_[yc * nc + xc]; j >= 0; j = cell_next_[j]) {
          if (j <= i) continue;
          const double dx = box.min_image(x[j] - x[i]);
          const double dy = box.min_image(y[j] - y[i]);
          const int k = species[i] + species[j];
          if (dx * dx + dy * dy < sp.pair_by_index(k).list_cut2) {
            partner_.push_back(j);
            kind_.push_back(static_cast<std::uint8_t>(k));
          }
        }
      }
    }
    // Sorted rows make the list a function of the positions alone (and allow the merge below).
    // Rows hold a handful of partners: insertion sort, in place.
    for (std::size_t a = row_begin + 1; a < partner_.size(); ++a) {
      const std::int32_t p = partner_[a];
      const std::uint8_t kk = kind_[a];
      std::size_t b = a;
      for (; b > row_begin && partner_[b - 1] > p; --b) {
        partner_[b] = partner_[b - 1];
        kind_[b] = kind_[b - 1];
      }
      partner_[b] = p;
      kind_[b] = kk;
    }
    row_start_[i + 1] = static_cast<std::uint32_t>(partner_.size());
  }
  bridge_.assign(partner_.size(), 0);

  if (!carry || old_start.empty()) return;
  for (int i = 0; i < n; ++i) {
    std::uint32_t a = old_start[i];
    const std::uint32_t a_end = old_start[i + 1];
    std::uint32_t b = row_start_[i];
    const std::uint32_t b_end = row_start_[i + 1];
    for (; a < a_end; ++a) {
      if (!old_bridge[a]) continue;
      while (b < b_end && partner_[b] < old_partner[a]) ++b;
      if (b == b_end || partner_[b] != old_partner[a]) {
        throw std::runtime_error("neighbour list: live bridge between disks " + std::to_string(i) +
                                 " and " + std::to_string(old_partner[a]) +
                                 " fell out of the list (a disk moved more than half the skin"
                                 " in one step)");
      }
      bridge_[b] = 1;
    }
  }
}

std::int64_t NeighbourList::bridge_count() const {
  return std::count(bridge_.begin(), bridge_.end(), std::uint8_t{1});
}

std::vector<IdPair> NeighbourList::bridge_table(const std::vector<std::int32_t>& id) const {
  std::vector<IdPair> table;
  const int n = static_cast<int>(row_start_.size()) - 1;
  for (int i = 0; i < n; ++i) {
    for (std::uint32_t k = row_start_[i]; k < row_start_[i + 1]; ++k) {
      if (!bridge_[k]) continue;
      const std::int32_t a = id[i], b = id[partner_[k]];
      table.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(table.begin(), table.end());
  return table;
}

void NeighbourList::set_bridges(const std::vector<IdPair>& table,
                                const std::vector<std::int32_t>& id) {
  std::vector<std::int32_t> index_of(id.size());
  for (std::size_t i = 0; i < id.size(); ++i) index_of[id[i]] = static_cast<std::int32_t>(i);
  std::fill(bridge_.begin(), bridge_.end(), 0);
  for (const IdPair& p : table) {
    int i = index_of[p.lo], j = index_of[p.hi];
    if (i > j) std::swap(i, j);
    const auto first = partner_.begin() + row_start_[i];
    const auto last = partner_.begin() + row_start_[i + 1];
    const auto it = std::lower_bound(first, last, j);
    if (it == last || *it != j) {
      throw std::runtime_error("bridge between disks " + std::to_string(p.lo) + " and " +
                               std::to_string(p.hi) + " is not a neighbour pair");
    }
    bridge_[it - partner_.begin()] = 1;
  }
}

bool NeighbourList::contains(int i, int j) const {
  if (i > j) std::swap(i, j);
  const auto first = partner_.begin() + row_start_[i];
  const auto last = partner_.begin() + row_start_[i + 1];
  return std::binary_search(first, last, j);
}

std::vector<std::pair<int, int>> brute_force_pairs(const std::vector<double>& x,
                                                   const std::vector<double>& y,
                                                   const std::vector<std::uint8_t>& species,
                                                   const Box& box, const DiskSpecies& sp) {
  std::vector<std::pair<int, int>> pairs;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = box.min_image(x[j] - x[i]);
      const double dy = box.min_image(y[j] - y[i]);
      const double reach = sp.pair(species[i], species[j]).reach;
      if (dx * dx + dy * dy <= reach * reach) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

std::vector<std::pair<int, int>> missing_pairs(const NeighbourList& list,
                                               const std::vector<double>& x,
                                               const std::vector<double>& y,
                                               const std::vector<std::uint8_t>& species,
                                               const Box& box, const DiskSpecies& sp) {
  std::vector<std::pair<int, int>> missing;
  for (const auto& [i, j] : brute_force_pairs(x, y, species, box, sp)) {
    if (!list.contains(i, j)) missing.emplace_back(i, j);
  }
  return missing;
}

}  // namespace wetsim
