// A random packing of a few hundred disks with random bridges, for the pair loops' tests
// (test_pair_forces.cpp, test_full_pair_kernel.cpp): the species' radii computed independently
// of DiskSpecies, random sequential placement, bridges on about half the near pairs.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "model/box.h"
#include "model/capillary_bridge.h"
#include "model/disk_species.h"
#include "neighbours/neighbour_list.h"
#include "state/rng.h"

namespace wetsim::random_disks {

inline constexpr double kC = 100.0;
inline constexpr double kRatio = 1.4;
inline const double kRadius[2] = {1.0 / 2.4, 1.4 / 2.4};  // independent of DiskSpecies

struct Config {
  std::vector<double> x, y;
  std::vector<std::uint8_t> species;
  std::vector<std::int32_t> id;
};

// Random sequential placement, half small half large, no overlap beyond 25 % of R_i + R_j.
inline Config random_packing(int n, double L, std::uint64_t seed) {
  Rng rng(seed);
  const Box box(L);
  Config c;
  while (static_cast<int>(c.x.size()) < n) {
    const int i = static_cast<int>(c.x.size()), s = i % 2;
    const double x = rng.uniform() * L, y = rng.uniform() * L;
    bool ok = true;
    for (int j = 0; j < i && ok; ++j) {
      const double dx = box.min_image(c.x[j] - x), dy = box.min_image(c.y[j] - y);
      const double sigma = kRadius[s] + kRadius[c.species[j]];
      ok = dx * dx + dy * dy >= 0.5625 * sigma * sigma;
    }
    if (!ok) continue;
    c.x.push_back(x);
    c.y.push_back(y);
    c.species.push_back(std::uint8_t(s));
    c.id.push_back(i);
  }
  return c;
}

// Bridges on about half of the pairs closer than R_i + R_j + 2 s_c (memory indices, i < j):
// some of them are stretched beyond s_c and rupture.
inline std::vector<std::pair<int, int>> random_bridges(const Config& c, const Box& box,
                                                       const DiskSpecies& sp, double s_c,
                                                       Rng& rng) {
  std::vector<std::pair<int, int>> b;
  const int n = static_cast<int>(c.x.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = box.min_image(c.x[j] - c.x[i]), dy = box.min_image(c.y[j] - c.y[i]);
      const double far = sp.pair(c.species[i], c.species[j]).sigma + 2 * s_c;
      if (dx * dx + dy * dy <= far * far && rng.uniform() < 0.5) b.emplace_back(i, j);
    }
  }
  return b;
}

inline std::vector<IdPair> to_ids(const std::vector<std::pair<int, int>>& b,
                                  const std::vector<std::int32_t>& id) {
  std::vector<IdPair> t;
  for (auto [i, j] : b) t.push_back({std::min(id[i], id[j]), std::max(id[i], id[j])});
  std::sort(t.begin(), t.end());
  return t;
}

struct ManyDisks {
  double eps = 0.01;
  Box box{18.0};
  DiskSpecies sp{kRatio, kC, eps, 0.3};
  CapillaryBridge br{eps};
  Config c;
  std::vector<std::pair<int, int>> bridged;
  explicit ManyDisks(std::uint64_t seed) : c(random_packing(300, 18.0, seed)) {
    Rng rng(seed + 1);
    bridged = random_bridges(c, box, sp, eps, rng);
  }
  NeighbourList list_for(const Config& k) const {  // built, with the same bridges (by id)
    NeighbourList l;
    l.rebuild(k.x, k.y, k.species, box, sp, false);
    l.set_bridges(to_ids(bridged, c.id), k.id);
    return l;
  }
};

}  // namespace wetsim::random_disks
