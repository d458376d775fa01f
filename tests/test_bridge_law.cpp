// A bridge law added through sim/model/bridge_law.h alone (the tests' FallingPull,
// falling_pull.h): the half loop, the full kernel's scalar, AVX2 and AVX-512 rows and the exact
// bridge events all take it, the three builds of the rows give one set of bits, the full
// kernel agrees with the half loop as it does under the paper's law, and the forces, ruptures
// and energies are the law's own (against an O(N^2) loop that writes the law out by hand).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <set>
#include <utility>
#include <vector>

#include "falling_pull.h"
#include "forces/full_pair_kernel.h"
#include "forces/full_pair_rows_scalar.h"
#include "forces/half_pair_loop.h"
#include "integrate/exact_bridge_events.h"
#include "model/bridge_law.h"
#include "random_disks.h"
#include "two_body.h"

namespace wetsim {
namespace {

using random_disks::ManyDisks;
using test_laws::FallingPull;

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Evaluation {
  NeighbourList half;
  FullNeighbourList full;
  std::vector<double> fx, fy;
  BridgeEvents events;
  PairForceSums sums;
};

PairForceOptions options(BridgeEvents* events) {
  PairForceOptions o;
  o.events = events;
  return o;
}

template <class Bridge>
Evaluation half_loop(const ManyDisks& m, double a) {
  Evaluation r;
  r.half = m.list_for(m.c);
  r.fx.assign(m.c.x.size(), 0.0);
  r.fy.assign(m.c.x.size(), 0.0);
  EXPECT_TRUE(with_repulsion_law(a, [&]<class Law>() {
    r.sums = half_pair_forces<Law, Bridge>(m.c.x, m.c.y, r.fx, r.fy, r.half, m.box, m.sp, m.br,
                                           options(&r.events));
  }));
  return r;
}

Evaluation full_rows_run(const ManyDisks& m, full_rows::RowsFunction rows) {
  Evaluation r;
  r.half = m.list_for(m.c);
  r.fx.assign(m.c.x.size(), 7.0);  // garbage: the rows must overwrite
  r.fy.assign(m.c.x.size(), -7.0);
  r.sums = full_rows::run_rows(rows, m.c.x, m.c.y, r.fx, r.fy, r.full, r.half, m.box, m.sp, m.br,
                               options(&r.events));
  return r;
}

full_rows::RowsFunction falling_pull_rows_scalar(double a) {
  full_rows::RowsFunction f = nullptr;
  with_repulsion_law(a, [&]<class Law>() { f = &full_rows::rows_scalar<Law, FallingPull, true>; });
  return f;
}

void expect_same_events(const BridgeEvents& a, const BridgeEvents& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t e = 0; e < a.size(); ++e) {
    EXPECT_EQ(a[e].i, b[e].i);
    EXPECT_EQ(a[e].j, b[e].j);
    EXPECT_EQ(a[e].ruptured, b[e].ruptured);
    EXPECT_TRUE(same_bits(a[e].s, b[e].s)) << "event " << e;
  }
}

void expect_same_decisions(const Evaluation& a, const Evaluation& b) {
  EXPECT_EQ(a.half.bridge(), b.half.bridge());
  EXPECT_EQ(a.sums.formed, b.sums.formed);
  EXPECT_EQ(a.sums.ruptures, b.sums.ruptures);
  EXPECT_EQ(a.sums.max_overlap, b.sums.max_overlap);
  EXPECT_TRUE(same_bits(a.sums.bridge_loss, b.sums.bridge_loss));
  expect_same_events(a.events, b.events);
}

TEST(BridgeLaw, ATestLawRunsThroughEveryLoopWithOneSetOfBits) {
  ASSERT_TRUE(cpu_has_lanes(PairKernelLanes::kAvx512) && cpu_has_lanes(PairKernelLanes::kAvx2))
      << "this CPU lacks AVX-512 or AVX2: those builds cannot be compared here";
  for (std::uint64_t seed : {20240611u, 4242u}) {
    const ManyDisks m(seed);
    for (double a : {0.5, 1.5}) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " a " << a);
      const Evaluation scalar = full_rows_run(m, falling_pull_rows_scalar(a));
      for (auto rows : {test_laws::falling_pull_rows_avx2(a),
                        test_laws::falling_pull_rows_avx512(a)}) {
        ASSERT_NE(rows, nullptr);
        const Evaluation v = full_rows_run(m, rows);
        EXPECT_TRUE(same_bits(scalar.fx, v.fx));
        EXPECT_TRUE(same_bits(scalar.fy, v.fy));
        expect_same_decisions(scalar, v);
      }
      // The full kernel against the half loop, as under the paper's law: forces to rounding,
      // every decision, count, energy booked and event exactly.
      const Evaluation half = half_loop<FallingPull>(m, a);
      double worst = 0, fmax = 0;
      for (std::size_t i = 0; i < half.fx.size(); ++i) {
        worst = std::max({worst, std::abs(scalar.fx[i] - half.fx[i]),
                          std::abs(scalar.fy[i] - half.fy[i])});
        fmax = std::max(fmax, std::abs(half.fx[i]));
      }
      EXPECT_GT(fmax, 1.0);
      EXPECT_LT(worst, 1e-12 * fmax);
      expect_same_decisions(scalar, half);
      EXPECT_GT(half.sums.ruptures, 0u);
      EXPECT_GT(half.sums.formed, 0u);
    }
  }
}

// The law written out by hand over all pairs: a bridge held while s <= s_c / 2, formed at touch,
// pulling with 1 - s / s_c, its potential s - s^2 / (2 s_c) booked at each event.
struct HandWritten {
  std::vector<double> fx, fy;
  std::uint64_t ruptures = 0, formed = 0;
  double loss = 0;
};

HandWritten by_hand(const ManyDisks& m) {
  HandWritten h;
  const int n = static_cast<int>(m.c.x.size());
  h.fx.assign(n, 0.0);
  h.fy.assign(n, 0.0);
  const std::set<std::pair<int, int>> bridged(m.bridged.begin(), m.bridged.end());
  const double s_c = m.br.s_c;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = m.box.min_image(m.c.x[j] - m.c.x[i]);
      const double dy = m.box.min_image(m.c.y[j] - m.c.y[i]);
      const PairConstants& pc = m.sp.pair(m.c.species[i], m.c.species[j]);
      const double r = std::hypot(dx, dy), s = r - pc.sigma;
      const bool before = bridged.count({i, j}) > 0;
      const bool after = before ? s <= 0.5 * s_c : r <= pc.sigma;
      const double u = s - s * s / (2 * s_c);
      if (before && !after) ++h.ruptures, h.loss += u;
      if (!before && after) ++h.formed, h.loss -= u;
      double f = after ? -(1.0 - s / s_c) : 0.0;
      if (s < 0) f += pc.C_ij * std::sqrt(-s);
      h.fx[i] -= f * dx / r;
      h.fy[i] -= f * dy / r;
      h.fx[j] += f * dx / r;
      h.fy[j] += f * dy / r;
    }
  }
  return h;
}

TEST(BridgeLaw, TheTestLawsForcesRupturesAndEnergyAreItsOwn) {
  const ManyDisks m(20240611);
  const Evaluation falling = half_loop<FallingPull>(m, 0.5);
  const HandWritten h = by_hand(m);
  double worst = 0, fmax = 0;
  for (std::size_t i = 0; i < h.fx.size(); ++i) {
    worst = std::max({worst, std::abs(falling.fx[i] - h.fx[i]), std::abs(falling.fy[i] - h.fy[i])});
    fmax = std::max(fmax, std::abs(h.fx[i]));
  }
  EXPECT_LT(worst, 1e-11 * fmax);
  EXPECT_EQ(falling.sums.ruptures, h.ruptures);
  EXPECT_EQ(falling.sums.formed, h.formed);
  EXPECT_NEAR(falling.sums.bridge_loss, h.loss, 1e-12 * std::abs(h.loss) + 1e-15);
  // And not the paper's: its bridges hold to s_c, so fewer of them end (over a few packings,
  // since one has only a handful of bridges stretched between s_c / 2 and s_c).
  std::uint64_t falling_ruptures = 0, constant_ruptures = 0;
  for (std::uint64_t seed : {20240611u, 4242u, 99u, 77u}) {
    const ManyDisks k(seed);
    falling_ruptures += half_loop<FallingPull>(k, 0.5).sums.ruptures;
    constant_ruptures += half_loop<BridgeLaw>(k, 0.5).sums.ruptures;
  }
  std::cout << "  ruptures over four packings: " << falling_ruptures << " under the test law, "
            << constant_ruptures << " under the paper's\n";
  EXPECT_GT(falling_ruptures, constant_ruptures);
  EXPECT_FALSE(same_bits(falling.fx, half_loop<BridgeLaw>(m, 0.5).fx));
}

// Bridge events placed inside the step under the test law: a rupture is placed at the law's
// rupture distance s_c / 2 and books the law's potential there, F_c (3/8) s_c, not the paper's
// eps; momentum stays exactly zero.
TEST(BridgeLaw, ExactEventsPlaceTheTestLawsRuptureAndBookItsPotential) {
  const double eps = 0.01, dt = 1e-3, V = 0.5;
  testing::Scene sc(20.0, eps, 1.5, true);
  const DiskSpecies sp(1.4, 100.0, eps, 0.3);
  const double m0 = sp.mass(kSmall), m1 = sp.mass(kLarge), M = m0 + m1;
  const double sigma = sp.radius(kSmall) + sp.radius(kLarge);
  // After the drift: separation just past s_c / 2, separating at V (half-step velocities).
  const double s1 = 0.5 * eps + 0.3 * V * dt;
  testing::add_disk(sc.s, kSmall, 10.0 - m1 / M * (sigma + s1), 10.0, -V * m1 / M, 0.0);
  testing::add_disk(sc.s, kLarge, 10.0 + m0 / M * (sigma + s1), 10.0, V * m0 / M, 0.0);
  sc.start("verlet", dt);
  ASSERT_EQ(sc.ff->species().mass(kSmall), m0);  // the scene's species are these
  const BridgeEvents events = {{0, 1, 1, true, s1}};  // pair kind 1: small-large
  ExactBridgeEvents placed;
  const double change = placed.place_with<FallingPull>(events, sc.s, *sc.ff, dt, 1.0);
  const double s_r = 0.5 * eps;
  const double u_rupture = s_r - s_r * s_r / (2 * eps);  // 3/8 eps
  const double u_seen = s1 - s1 * s1 / (2 * eps);
  EXPECT_NEAR(u_rupture, 0.375 * eps, 1e-15);
  EXPECT_NEAR(change, u_rupture - u_seen, 1e-15);
  // The paper's law books its own potential at its own rupture distance, F_c (s_c - s1).
  ExactBridgeEvents paper;
  EXPECT_NEAR(paper.place_with<BridgeLaw>(events, sc.s, *sc.ff, dt, 1.0), eps - s1, 1e-15);
  placed.apply(sc.s, sc.ff->inv_mass());
  EXPECT_NEAR(m0 * sc.s.vx[0] + m1 * sc.s.vx[1], 0.0, 1e-16);
}

}  // namespace
}  // namespace wetsim
