// Cell list + Verlet list with a skin (docs/architecture.md, "Numerics"). A half list in CSR form:
// row i holds the partners j > i (memory indices, sorted) within sqrt(list_cut2) of the pair's
// species, i.e. R_i + R_j + s_c + skin, so every pair that touches or carries a live bridge before
// the next rebuild is in it. The bridge flag of each pair sits beside it (the pair history of
// LAMMPS' fix neigh/history): rebuild() carries every flag over to the new list and refuses to
// drop a live bridge. The bridge table keyed by stable disk ids is what a checkpoint stores.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "model/box.h"
#include "model/disk_species.h"

namespace wetsim {

struct IdPair {
  std::int32_t lo = 0, hi = 0;  // disk ids, lo < hi
  auto operator<=>(const IdPair&) const = default;
};

class NeighbourList {
 public:
  // Builds from positions already wrapped into [0, L). If `carry` is true, bridge flags of the
  // current list are carried into the new one (throws std::runtime_error if one is lost).
  void rebuild(const std::vector<double>& x, const std::vector<double>& y,
               const std::vector<std::uint8_t>& species, const Box& box, const DiskSpecies& sp,
               bool carry);

  std::size_t size() const { return partner_.size(); }
  const std::vector<std::uint32_t>& row_start() const { return row_start_; }
  const std::vector<std::int32_t>& partner() const { return partner_; }
  const std::vector<std::uint8_t>& kind() const { return kind_; }
  // Write access to the flags counts as a change (generation()); read access does not.
  std::vector<std::uint8_t>& bridge() {
    ++generation_;
    return bridge_;
  }
  const std::vector<std::uint8_t>& bridge() const { return bridge_; }
  // Changes with every rebuild and every write access to the flags, so that a list derived
  // from this one (full_list.h) knows when to rebuild itself.
  std::uint64_t generation() const { return generation_; }
  // The flags for a derived list that writes back exactly the decisions it holds itself, so
  // the two stay equal without a rebuild (full_pair_kernel.h).
  std::uint8_t* bridge_keeping_generation() { return bridge_.data(); }

  std::int64_t bridge_count() const;
  // Live bridges as sorted id pairs, and the reverse (after a rebuild from the same positions).
  std::vector<IdPair> bridge_table(const std::vector<std::int32_t>& id) const;
  void set_bridges(const std::vector<IdPair>& table, const std::vector<std::int32_t>& id);
  bool contains(int i, int j) const;  // memory indices

 private:
  // The four parts of a rebuild: disks into cells, each cell's stencil (once per grid), the
  // rows of the new list, the old list's bridges onto it.
  void bin(const std::vector<double>& x, const std::vector<double>& y, const Box& box, int nc);
  void build_stencils(int nc);
  void build_rows(const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<std::uint8_t>& species, const Box& box, const DiskSpecies& sp);
  void carry_bridges();

  std::vector<std::uint32_t> row_start_;
  std::vector<std::int32_t> partner_;
  std::vector<std::uint8_t> kind_;    // species pair index (0 ss, 1 sl, 2 ll)
  std::vector<std::uint8_t> bridge_;  // 1 = live bridge
  std::uint64_t generation_ = 1;
  // scratch of rebuild(), kept to avoid reallocation: cell of each disk, the cells' members
  std::vector<std::int32_t> cell_of_disk_, cell_members_;
  std::vector<std::uint32_t> cell_start_, cell_fill_;
  struct CellRun {
    int first, end;  // cells [first, end) of one row of a stencil
  };
  static constexpr int kRunsPerCell = 6;
  std::vector<CellRun> runs_;  // kRunsPerCell per cell, for a grid of runs_nc_ x runs_nc_
  int runs_nc_ = 0;
  std::vector<std::uint32_t> old_start_;  // the previous list, while its bridges are carried
  std::vector<std::int32_t> old_partner_;
  std::vector<std::uint8_t> old_bridge_;
};

// The O(N^2) yardstick: every pair (i < j) closer than R_i + R_j + s_c under minimum image.
std::vector<std::pair<int, int>> brute_force_pairs(const std::vector<double>& x,
                                                   const std::vector<double>& y,
                                                   const std::vector<std::uint8_t>& species,
                                                   const Box& box, const DiskSpecies& sp);
// Pairs of brute_force_pairs() missing from the list (empty when the list is complete).
std::vector<std::pair<int, int>> missing_pairs(const NeighbourList& list,
                                               const std::vector<double>& x,
                                               const std::vector<double>& y,
                                               const std::vector<std::uint8_t>& species,
                                               const Box& box, const DiskSpecies& sp);

}  // namespace wetsim
