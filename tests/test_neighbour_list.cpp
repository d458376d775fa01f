// Neighbour list (docs/architecture.md, "Numerics"): completeness against O(N^2), structure of the
// CSR half list, bridge flags carried through rebuilds, the id-keyed bridge table, and ForceField's
// optional neighbour check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "forces/force_field.h"
#include "forces/pair_forces.h"
#include "model/box.h"
#include "model/disk_species.h"
#include "neighbours/neighbour_list.h"
#include "spec/run_spec.h"
#include "state/rng.h"
#include "state/state.h"

namespace wetsim {
namespace {

constexpr double kRatio = 1.4, kC = 100.0, kEps = 0.01;

struct Config {
  std::vector<double> x, y;
  std::vector<std::uint8_t> species;
  std::vector<std::int32_t> id;
};

// n disks at uniform random positions (half small, half large) plus disks pinned to the
// edges and corners of the box: x, y in {0, tiny, L - tiny, the double just below L}.
// Ids are a random permutation of 0..n-1 so that id and memory index differ.
Config random_config(int n, double L, std::uint64_t seed) {
  Rng rng(seed);
  Config c;
  const double below_L = std::nextafter(L, 0.0);
  const double edge[] = {0.0, 1e-13, 0.3, L - 0.3, L - 1e-13, below_L};
  for (double ex : edge) {
    for (double ey : edge) {
      c.x.push_back(ex);
      c.y.push_back(ey);
    }
    c.x.push_back(ex);  // edge disks at random heights, and their transposes
    c.y.push_back(rng.uniform() * L);
    c.y.push_back(ex);
    c.x.push_back(rng.uniform() * L);
  }
  while (static_cast<int>(c.x.size()) < n) {
    c.x.push_back(rng.uniform() * L);
    c.y.push_back(rng.uniform() * L);
  }
  for (std::size_t i = 0; i < c.x.size(); ++i) c.species.push_back(std::uint8_t(i % 2));
  c.id.resize(c.x.size());
  std::iota(c.id.begin(), c.id.end(), 0);
  for (int k = static_cast<int>(c.id.size()) - 1; k > 0; --k) {
    std::swap(c.id[k], c.id[rng.next() % (k + 1)]);
  }
  return c;
}

int disks_for(double L) {
  return static_cast<int>(0.75 * L * L / DiskSpecies(kRatio, kC, kEps, 0).mean_area());
}

// Every pair (i < j) with r^2 < list_cut2, computed the way the list defines it.
std::set<std::pair<int, int>> pairs_within_cut(const Config& c, const Box& box,
                                               const DiskSpecies& sp) {
  std::set<std::pair<int, int>> out;
  const int n = static_cast<int>(c.x.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = box.min_image(c.x[j] - c.x[i]), dy = box.min_image(c.y[j] - c.y[i]);
      if (dx * dx + dy * dy < sp.pair(c.species[i], c.species[j]).list_cut2) out.emplace(i, j);
    }
  }
  return out;
}

// 6. Completeness, and 7. structure: unique, sorted, within the cutoff, right kind.
TEST(NeighbourList, CompleteAndWellFormed) {
  for (double L : {18.0, 23.7}) {
    for (double skin : {0.1, 0.5}) {
      for (std::uint64_t seed : {1u, 2u, 3u}) {
        SCOPED_TRACE(testing::Message() << "L=" << L << " skin=" << skin << " seed=" << seed);
        const Config c = random_config(disks_for(L), L, seed);
        const Box box(L);
        const DiskSpecies sp(kRatio, kC, kEps, skin);
        NeighbourList list;
        list.rebuild(c.x, c.y, c.species, box, sp, false);
        const int n = static_cast<int>(c.x.size());
        EXPECT_TRUE(missing_pairs(list, c.x, c.y, c.species, box, sp).empty());

        const auto& start = list.row_start();
        const auto& partner = list.partner();
        ASSERT_EQ(start.size(), static_cast<std::size_t>(n + 1));
        EXPECT_EQ(start[0], 0u);
        EXPECT_EQ(start[n], list.size());
        ASSERT_EQ(list.kind().size(), list.size());
        EXPECT_EQ(list.bridge().size(), list.size());
        EXPECT_EQ(list.bridge_count(), 0);
        std::set<std::pair<int, int>> listed;
        for (int i = 0; i < n; ++i) {
          ASSERT_LE(start[i], start[i + 1]);
          for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
            const int j = partner[k];
            ASSERT_GT(j, i);
            ASSERT_LT(j, n);
            if (k > start[i]) {
              EXPECT_LT(partner[k - 1], j) << "row " << i << " not strictly sorted";
            }
            EXPECT_EQ(list.kind()[k], c.species[i] + c.species[j]);
            const double dx = box.min_image(c.x[j] - c.x[i]);
            const double dy = box.min_image(c.y[j] - c.y[i]);
            EXPECT_LT(dx * dx + dy * dy, sp.pair(c.species[i], c.species[j]).list_cut2);
            EXPECT_TRUE(listed.emplace(i, j).second) << "duplicate pair " << i << "," << j;
          }
        }
        // Exactly the pairs within the list radius: none missing, none extra.
        EXPECT_EQ(listed, pairs_within_cut(c, box, sp));
        // Disk 0 sits at (0, 0); 5 at (0, below L), 40 at (below L, 0), 45 at (below L, below L):
        // neighbours through the edges and through the corner.
        ASSERT_EQ(c.x[45], std::nextafter(L, 0.0));
        ASSERT_EQ(c.y[45], std::nextafter(L, 0.0));
        for (int j : {1, 5, 40, 45}) {
          EXPECT_TRUE(list.contains(0, j)) << j;
          EXPECT_TRUE(list.contains(j, 0)) << j;
        }
        // The reference itself: brute_force_pairs are those within R_i + R_j + s_c.
        for (auto [i, j] : brute_force_pairs(c.x, c.y, c.species, box, sp)) {
          const double dx = box.min_image(c.x[j] - c.x[i]), dy = box.min_image(c.y[j] - c.y[i]);
          ASSERT_LE(std::sqrt(dx * dx + dy * dy),
                    sp.pair(c.species[i], c.species[j]).reach + 1e-12);
        }
      }
    }
  }
}

// One list rebuilt again and again, as in a run: its buffers are reused (double-buffered), and
// list sizes that shrink and grow again must not leave a stale entry or a wrong kind behind.
// (A first version grew the partner buffer without the kind buffer: kinds written past the
// end were reset to 0 by the final resize, and dynamics changed silently.)
TEST(NeighbourList, RebuiltListsStayExactWhileTheirSizeChanges) {
  const double L = 18.0;
  const Box box(L);
  const DiskSpecies sp(kRatio, kC, kEps, 0.3);
  NeighbourList list;
  std::size_t smallest = std::numeric_limits<std::size_t>::max(), largest = 0;
  int k = 0;
  for (int n : {400, 60, 400, 150, 400, 80, 400}) {
    for (bool carry : {false, true}) {
      SCOPED_TRACE(testing::Message() << "rebuild " << k++ << " n=" << n << " carry=" << carry);
      const Config c = random_config(n, L, 100 + n + carry);
      list.rebuild(c.x, c.y, c.species, box, sp, carry);
      const int m = static_cast<int>(c.x.size());  // n, or the disks pinned to the edges
      ASSERT_EQ(list.kind().size(), list.size());
      ASSERT_EQ(list.bridge().size(), list.size());
      std::set<std::pair<int, int>> listed;
      for (int i = 0; i < m; ++i) {
        for (std::uint32_t e = list.row_start()[i]; e < list.row_start()[i + 1]; ++e) {
          const int j = list.partner()[e];
          ASSERT_EQ(list.kind()[e], c.species[i] + c.species[j]) << i << "," << j;
          ASSERT_EQ(list.bridge()[e], 0);
          listed.emplace(i, j);
        }
      }
      EXPECT_EQ(listed, pairs_within_cut(c, box, sp));
      smallest = std::min(smallest, list.size());
      largest = std::max(largest, list.size());
    }
  }
  EXPECT_GT(largest, 3 * smallest);  // the sizes did swing
}

TEST(NeighbourList, SmallestBoxAndTooSmallBox) {
  const DiskSpecies sp(kRatio, kC, kEps, 0.3);
  const double L3 = 3.0 * sp.max_list_cut() + 1e-9;  // exactly three cells
  const Config c = random_config(20, L3, 5);
  NeighbourList list;
  list.rebuild(c.x, c.y, c.species, Box(L3), sp, false);
  EXPECT_EQ(list.size(), pairs_within_cut(c, Box(L3), sp).size());
  EXPECT_TRUE(missing_pairs(list, c.x, c.y, c.species, Box(L3), sp).empty());
  const double L2 = 3.0 * sp.max_list_cut() - 1e-9;
  EXPECT_THROW(list.rebuild(c.x, c.y, c.species, Box(L2), sp, false), std::runtime_error);
}

// Bridges on about half of the pairs within reach (R_i + R_j + s_c), as id pairs.
std::vector<IdPair> random_bridge_table(const Config& c, const Box& box, const DiskSpecies& sp,
                                        Rng& rng) {
  std::vector<IdPair> t;
  for (auto [i, j] : brute_force_pairs(c.x, c.y, c.species, box, sp)) {
    if (rng.uniform() < 0.5) t.push_back({std::min(c.id[i], c.id[j]), std::max(c.id[i], c.id[j])});
  }
  std::sort(t.begin(), t.end());
  return t;
}

// 8. Bridges survive rebuilds.
TEST(NeighbourList, BridgesSurviveRebuilds) {
  for (double skin : {0.1, 0.5}) {
    SCOPED_TRACE(testing::Message() << "skin=" << skin);
    const double L = 18.0;
    const Config c0 = random_config(disks_for(L), L, 17);
    const Box box(L);
    const DiskSpecies sp(kRatio, kC, kEps, skin);
    Rng rng(23);
    const auto table = random_bridge_table(c0, box, sp, rng);
    ASSERT_GT(table.size(), 50u);
    NeighbourList list;
    list.rebuild(c0.x, c0.y, c0.species, box, sp, false);
    list.set_bridges(table, c0.id);
    ASSERT_EQ(list.bridge_table(c0.id), table);
    for (int round = 0; round < 20; ++round) {
      // Each disk moves less than skin / 2 from its original place, so a bridged pair stays
      // within R_i + R_j + s_c + skin: inside the list radius.
      Config c = c0;
      int wrapped = 0;
      for (std::size_t i = 0; i < c.x.size(); ++i) {
        const double r = 0.4999 * skin * std::sqrt(rng.uniform());
        const double th = 2.0 * std::numbers::pi * rng.uniform();
        c.x[i] += r * std::cos(th);
        c.y[i] += r * std::sin(th);
        wrapped += box.wrap(c.x[i]) != 0;
        wrapped += box.wrap(c.y[i]) != 0;
      }
      EXPECT_GT(wrapped, 0);  // some edge disks did cross the boundary
      list.rebuild(c.x, c.y, c.species, box, sp, true);
      EXPECT_EQ(list.bridge_table(c.id), table) << "round " << round;
      EXPECT_EQ(list.bridge_count(), static_cast<std::int64_t>(table.size()));
      EXPECT_TRUE(missing_pairs(list, c.x, c.y, c.species, box, sp).empty());
    }
  }
}

TEST(NeighbourList, LosingABridgeThrows) {
  const double L = 18.0;
  const Box box(L);
  const DiskSpecies sp(kRatio, kC, kEps, 0.3);
  const Config c0 = random_config(disks_for(L), L, 31);
  Rng rng(3);
  const auto table = random_bridge_table(c0, box, sp, rng);
  ASSERT_FALSE(table.empty());
  NeighbourList list;
  list.rebuild(c0.x, c0.y, c0.species, box, sp, false);
  list.set_bridges(table, c0.id);
  // Send one disk of a bridged pair to the far side of the box.
  const int k =
      static_cast<int>(std::find(c0.id.begin(), c0.id.end(), table[0].hi) - c0.id.begin());
  Config c = c0;
  c.x[k] += 0.5 * L;
  c.y[k] += 0.5 * L;
  box.wrap(c.x[k]);
  box.wrap(c.y[k]);
  EXPECT_THROW(list.rebuild(c.x, c.y, c.species, box, sp, true), std::runtime_error);
  NeighbourList fresh;  // without carry the same move is fine and the bridges are gone
  fresh.rebuild(c0.x, c0.y, c0.species, box, sp, false);
  fresh.set_bridges(table, c0.id);
  EXPECT_NO_THROW(fresh.rebuild(c.x, c.y, c.species, box, sp, false));
  EXPECT_EQ(fresh.bridge_count(), 0);

  // Two disks: a bridge survives right inside the list radius and is lost right outside.
  for (int si = 0; si < 2; ++si) {
    for (int sj = 0; sj < 2; ++sj) {
      const double cut = std::sqrt(sp.pair(si, sj).list_cut2);
      const std::vector<std::uint8_t> s = {std::uint8_t(si), std::uint8_t(sj)};
      const std::vector<std::int32_t> id = {1, 0};
      const double x0 = 5.0, touch = x0 + sp.pair(si, sj).sigma;
      NeighbourList two;
      two.rebuild({x0, touch}, {2.0, 2.0}, s, box, sp, false);
      two.set_bridges({{0, 1}}, id);
      EXPECT_NO_THROW(two.rebuild({x0, x0 + cut * (1 - 1e-9)}, {2.0, 2.0}, s, box, sp, true));
      EXPECT_EQ(two.bridge_table(id), (std::vector<IdPair>{{0, 1}}));
      EXPECT_THROW(two.rebuild({x0, x0 + cut * (1 + 1e-9)}, {2.0, 2.0}, s, box, sp, true),
                   std::runtime_error);
    }
  }
}

// 9. bridge_table / set_bridges.
TEST(NeighbourList, BridgeTableRoundTrip) {
  const double L = 23.7;
  const Box box(L);
  const DiskSpecies sp(kRatio, kC, kEps, 0.3);
  const Config c = random_config(disks_for(L), L, 41);
  Rng rng(5);
  const auto a = random_bridge_table(c, box, sp, rng);
  const auto b = random_bridge_table(c, box, sp, rng);
  ASSERT_NE(a, b);
  NeighbourList list;
  list.rebuild(c.x, c.y, c.species, box, sp, false);
  list.set_bridges(a, c.id);
  EXPECT_EQ(list.bridge_table(c.id), a);
  EXPECT_EQ(list.bridge_count(), static_cast<std::int64_t>(a.size()));
  for (const IdPair& p : a) EXPECT_LT(p.lo, p.hi);
  // Flags sit on the right memory pairs.
  std::vector<int> index_of(c.id.size());
  for (std::size_t i = 0; i < c.id.size(); ++i) index_of[c.id[i]] = static_cast<int>(i);
  std::size_t flagged = 0;
  for (int i = 0; i + 1 < static_cast<int>(list.row_start().size()); ++i) {
    for (std::uint32_t k = list.row_start()[i]; k < list.row_start()[i + 1]; ++k) {
      const std::int32_t u = c.id[i], v = c.id[list.partner()[k]];
      const bool want =
          std::binary_search(a.begin(), a.end(), IdPair{std::min(u, v), std::max(u, v)});
      EXPECT_EQ(list.bridge()[k] != 0, want);
      flagged += want;
    }
  }
  EXPECT_EQ(flagged, a.size());
  // A second table replaces the first; a rebuild from the same positions restores it exactly.
  list.set_bridges(b, c.id);
  EXPECT_EQ(list.bridge_table(c.id), b);
  NeighbourList restored;
  restored.rebuild(c.x, c.y, c.species, box, sp, false);
  restored.set_bridges(list.bridge_table(c.id), c.id);
  EXPECT_EQ(restored.bridge(), list.bridge());
  list.set_bridges({}, c.id);
  EXPECT_EQ(list.bridge_count(), 0);
  // A pair that is not in the list.
  int far_i = -1, far_j = -1;
  for (int j = 1; j < static_cast<int>(c.x.size()) && far_i < 0; ++j) {
    if (!list.contains(0, j)) far_i = 0, far_j = j;
  }
  ASSERT_GE(far_i, 0);
  const IdPair bad{std::min(c.id[far_i], c.id[far_j]), std::max(c.id[far_i], c.id[far_j])};
  EXPECT_THROW(list.set_bridges({bad}, c.id), std::runtime_error);
}

// 10. ForceField with the neighbour check on.
State make_state(const Config& c) {
  State s;
  const std::size_t n = c.x.size();
  s.id = c.id;
  s.species = c.species;
  s.x = c.x;
  s.y = c.y;
  s.vx.assign(n, 0.0);
  s.vy.assign(n, 0.0);
  s.fx.assign(n, 0.0);
  s.fy.assign(n, 0.0);
  s.field_fy.assign(n, 0.0);
  s.image_x.assign(n, 0);
  s.image_y.assign(n, 0);
  return s;
}

TEST(NeighbourList, ForceFieldCheckNeighbours) {
  ModelParams model;  // L = 18, eps = 0.01, a = 1/2
  NumericsParams numerics;
  numerics.check_neighbours = true;
  ForceField ff(ModelConstants(model, numerics.skin), model, numerics);
  const Config c = random_config(disks_for(model.L), model.L, 77);
  State s = make_state(c);
  ff.bind(s);
  ff.rebuild(s, false);
  Environment env;
  PairForceSums sums;
  ASSERT_NO_THROW(sums = ff.compute(s, env));
  // Same forces as the reference with no bridges given: every touching pair forms one.
  std::vector<double> bfx, bfy;
  const PairForceSums ref = brute_force_pair_forces(model.exponent, s.x, s.y, bfx, bfy, s.species,
                                                    {}, ff.box(), ff.species(), ff.bridge());
  EXPECT_GT(ref.formed, 0u);
  EXPECT_EQ(sums.formed, ref.formed);
  EXPECT_EQ(s.pairs.bridge_count(), static_cast<std::int64_t>(ref.formed));
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(s.fx[i], bfx[i], 1e-12);
    EXPECT_NEAR(s.fy[i], bfy[i], 1e-12);
  }
  ASSERT_NO_THROW(sums = ff.compute(s, env));
  EXPECT_EQ(sums.formed, 0u);  // committed the first time
  EXPECT_EQ(ff.rebuilds(), 0u);
  // Small moves (below skin / 2): no rebuild, list still complete, check still passes.
  for (std::size_t i = 0; i < s.size(); ++i) s.x[i] += (i % 2 ? 0.1 : -0.1) * numerics.skin;
  EXPECT_NO_THROW(ff.compute(s, env));
  // A stale list (built from other positions) is caught by the check.
  const Config other = random_config(disks_for(model.L), model.L, 78);
  s.pairs.rebuild(other.x, other.y, s.species, ff.box(), ff.species(), false);
  EXPECT_THROW(ff.compute(s, env), std::logic_error);
}

}  // namespace
}  // namespace wetsim
