#include "neighbours/neighbour_list.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wetsim {

void NeighbourList::rebuild(const std::vector<double>& x, const std::vector<double>& y,
                            const std::vector<std::uint8_t>& species, const Box& box,
                            const DiskSpecies& sp, bool carry) {
  const int nc = static_cast<int>(std::floor(box.L() / sp.max_list_cut()));
  if (nc < 3) {
    throw std::runtime_error("neighbour list: box of side " + std::to_string(box.L()) +
                             " is smaller than three list cutoffs");
  }
  bin(x, y, box, nc);
  if (runs_nc_ != nc) build_stencils(nc);
  // The current list becomes the old one (double buffering: no allocation per rebuild).
  old_start_.swap(row_start_);
  old_partner_.swap(partner_);
  old_bridge_.swap(bridge_);
  if (!carry) old_start_.clear();
  build_rows(x, y, species, box, sp);
  if (carry && !old_start_.empty()) carry_bridges();
  ++generation_;
}

// Cells as contiguous runs of memory indices (a counting sort, ascending within each cell):
// the candidates of a row are read from a few short arrays instead of chasing a linked list,
// and since the disks are kept sorted by cell in memory (spatial_order.h) they sit close.
void NeighbourList::bin(const std::vector<double>& x, const std::vector<double>& y, const Box& box,
                        int nc) {
  const int n = static_cast<int>(x.size());
  const double inv_cell = nc / box.L();
  const std::size_t ncells = static_cast<std::size_t>(nc) * nc;
  cell_of_disk_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  for (int i = 0; i < n; ++i) {
    const int cx = std::min(static_cast<int>(x[i] * inv_cell), nc - 1);
    const int cy = std::min(static_cast<int>(y[i] * inv_cell), nc - 1);
    cell_of_disk_[i] = cy * nc + cx;
    ++cell_start_[cell_of_disk_[i] + 1];
  }
  for (std::size_t c = 1; c <= ncells; ++c) cell_start_[c] += cell_start_[c - 1];
  cell_members_.resize(n);
  cell_fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (int i = 0; i < n; ++i) cell_members_[cell_fill_[cell_of_disk_[i]]++] = i;
}

// Each cell's 3 x 3 stencil as runs of consecutive cells: one run per row of the stencil
// (two where it wraps around the box in x), in increasing cell order. A run's members are
// contiguous in cell_members_, so a row reads a few longer ranges instead of nine short ones
// (the exits of short loops of unpredictable length were most of a build). Kept while the
// grid stays the same.
void NeighbourList::build_stencils(int nc) {
  const std::size_t ncells = static_cast<std::size_t>(nc) * nc;
  runs_.assign(kRunsPerCell * ncells, {0, 0});
  for (int cy = 0; cy < nc; ++cy) {
    for (int cx = 0; cx < nc; ++cx) {
      CellRun* r = runs_.data() + kRunsPerCell * static_cast<std::size_t>(cy * nc + cx);
      int m = 0;
      for (int oy = -1; oy <= 1; ++oy) {
        const int row = ((cy + oy + nc) % nc) * nc;
        if (cx == 0) {
          r[m++] = {row, row + 2};
          r[m++] = {row + nc - 1, row + nc};
        } else if (cx == nc - 1) {
          r[m++] = {row + nc - 2, row + nc};
          r[m++] = {row, row + 1};
        } else {
          r[m++] = {row + cx - 1, row + cx + 2};
          r[m++] = {0, 0};  // empty
        }
      }
      std::sort(r, r + kRunsPerCell,
                [](const CellRun& u, const CellRun& v) { return u.first < v.first; });
    }
  }
  runs_nc_ = nc;
}

// Row i: the partners j > i within the list radius, sorted, with their species pair.
void NeighbourList::build_rows(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<std::uint8_t>& species, const Box& box,
                               const DiskSpecies& sp) {
  const int n = static_cast<int>(x.size());
  row_start_.assign(n + 1, 0);
  // partner_ and kind_ serve as buffers filled up to `used`, grown ahead of each row by the
  // number of candidates, so that a candidate is written unconditionally and kept by
  // advancing `used` (about a third are kept: a branch on it would mispredict).
  std::size_t used = 0;
  kind_.resize(partner_.size());  // the two buffers grow together (partner_ came from old_)
  // Raw pointers, hoisted: the byte stores into kind_ may alias anything, so the compiler
  // would otherwise reload every vector's data pointer after each of them.
  const double* px = x.data();
  const double* py = y.data();
  const std::uint8_t* pspecies = species.data();
  const std::int32_t* members = cell_members_.data();
  const std::uint32_t* cstart = cell_start_.data();
  for (int i = 0; i < n; ++i) {
    const std::size_t row_begin = used;
    const CellRun* runs = runs_.data() + kRunsPerCell * static_cast<std::size_t>(cell_of_disk_[i]);
    std::size_t candidates = 0;
    for (int m = 0; m < kRunsPerCell; ++m) {
      candidates += cstart[runs[m].end] - cstart[runs[m].first];
    }
    if (partner_.size() < used + candidates) {
      const std::size_t grown = std::max(2 * partner_.size(), used + candidates);
      partner_.resize(grown);
      kind_.resize(grown);
    }
    std::int32_t* out_partner = partner_.data();
    std::uint8_t* out_kind = kind_.data();
    const double xi = px[i], yi = py[i];
    const int si = pspecies[i];
    const double cut2[2] = {sp.pair_by_index(si).list_cut2, sp.pair_by_index(si + 1).list_cut2};
    for (int m = 0; m < kRunsPerCell; ++m) {
      const std::int32_t* member = members + cstart[runs[m].first];
      const std::int32_t* member_end = members + cstart[runs[m].end];
      // Every candidate is measured; a partner is kept if it lies above i and within the
      // list radius (no branch on either).
      for (; member < member_end; ++member) {
        const int j = *member;
        const double dx = box.min_image(px[j] - xi);
        const double dy = box.min_image(py[j] - yi);
        const int sj = pspecies[j];
        out_partner[used] = j;
        out_kind[used] = static_cast<std::uint8_t>(si + sj);
        used += (j > i) & (dx * dx + dy * dy < cut2[sj]);
      }
    }
    // Sorted rows make the list a function of the positions alone (and allow the merge in
    // carry_bridges). Rows hold a handful of partners: insertion sort, in place.
    for (std::size_t a = row_begin + 1; a < used; ++a) {
      const std::int32_t p = out_partner[a];
      const std::uint8_t kk = out_kind[a];
      std::size_t b = a;
      for (; b > row_begin && out_partner[b - 1] > p; --b) {
        out_partner[b] = out_partner[b - 1];
        out_kind[b] = out_kind[b - 1];
      }
      out_partner[b] = p;
      out_kind[b] = kk;
    }
    row_start_[i + 1] = static_cast<std::uint32_t>(used);
  }
  partner_.resize(used);
  kind_.resize(used);
  bridge_.assign(partner_.size(), 0);
}

// Every live bridge of the old list onto the same pair of the new one: both lists have sorted
// rows over the same memory indices, so each row is one merge.
void NeighbourList::carry_bridges() {
  const int n = static_cast<int>(row_start_.size()) - 1;
  for (int i = 0; i < n; ++i) {
    std::uint32_t a = old_start_[i];
    const std::uint32_t a_end = old_start_[i + 1];
    std::uint32_t b = row_start_[i];
    const std::uint32_t b_end = row_start_[i + 1];
    for (; a < a_end; ++a) {
      if (!old_bridge_[a]) continue;
      while (b < b_end && partner_[b] < old_partner_[a]) ++b;
      if (b == b_end || partner_[b] != old_partner_[a]) {
        throw std::runtime_error("neighbour list: live bridge between disks " + std::to_string(i) +
                                 " and " + std::to_string(old_partner_[a]) +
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
  ++generation_;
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
