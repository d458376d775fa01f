// Pair forces (docs/architecture.md, "The model"): soft-core repulsion, capillary bridge state
// machine, the list-based loop against the O(N^2) reference, permutation invariance and Newton's
// third law.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "forces/pair_forces.h"
#include "model/box.h"
#include "model/capillary_bridge.h"
#include "model/disk_species.h"
#include "neighbours/neighbour_list.h"
#include "random_disks.h"
#include "state/rng.h"

namespace wetsim {
namespace {

using random_disks::Config;
using random_disks::kC;
using random_disks::kRadius;
using random_disks::kRatio;
using random_disks::ManyDisks;
using random_disks::to_ids;

double C_ij(int si, int sj) {
  const double ri = kRadius[si], rj = kRadius[sj];
  return kC * std::sqrt(ri * rj / (ri + rj));
}
double expected_force(double a, int si, int sj, double delta) {
  return C_ij(si, sj) * std::pow(delta, a);
}
double expected_energy(double a, int si, int sj, double delta) {
  return C_ij(si, sj) * std::pow(delta, a + 1.0) / (a + 1.0);
}
void expect_rel(double got, double want, double tol = 1e-12) {
  EXPECT_NEAR(got, want, tol * std::max(std::abs(want), 1e-300)) << "want " << want;
}

// A small scene: disks, list, species constants.
struct Scene {
  Box box;
  DiskSpecies sp;
  CapillaryBridge br;
  NeighbourList list;
  std::vector<double> x, y, fx, fy;
  std::vector<std::uint8_t> species;
  std::vector<std::int32_t> id = {0, 1};

  // Two disks of species si, sj at (x0, y0), (x1, y1), list built.
  Scene(int si, int sj, double x0, double x1, double y0, double y1, double eps = 0.01)
      : box(18.0),
        sp(kRatio, kC, eps, 0.3),
        br{eps},
        x{x0, x1},
        y{y0, y1},
        fx(2, 7.0),
        fy(2, -7.0),  // garbage: pair_forces must overwrite
        species{std::uint8_t(si), std::uint8_t(sj)} {
    rebuild(false);
  }
  void rebuild(bool carry) { list.rebuild(x, y, species, box, sp, carry); }
  PairForceSums forces(double a, bool bridges, bool commit = true, bool energy = false) {
    PairForceOptions o;
    o.bridges = bridges;
    o.commit = commit;
    o.energy = energy;
    return pair_forces(a, x, y, fx, fy, list, box, sp, br, o);
  }
};

const double kExponents[2] = {0.5, 1.5};
const std::pair<int, int> kKinds[3] = {{0, 1}, {0, 0}, {1, 1}};

// 1. Repulsion only: magnitude, direction, Newton's third law, periodic boundary.
TEST(PairForces, RepulsionTwoDisks) {
  for (double a : kExponents) {
    for (auto [si, sj] : kKinds) {
      for (double delta : {1e-6, 1e-3, 0.05, 0.3}) {
        for (double th : {0.0, 0.7}) {  // along x, and oblique
          SCOPED_TRACE(testing::Message() << "a=" << a << " si=" << si << " sj=" << sj
                                          << " delta=" << delta << " theta=" << th);
          const double sigma = kRadius[si] + kRadius[sj], r = sigma - delta;
          Scene sc(si, sj, 9.0, 9.0 + r * std::cos(th), 7.0, 7.0 + r * std::sin(th));
          sc.forces(a, false);
          const double dx = sc.x[1] - sc.x[0], dy = sc.y[1] - sc.y[0];  // as the engine sees it
          const double rr = std::sqrt(dx * dx + dy * dy);
          const double f = expected_force(a, si, sj, sigma - rr);
          expect_rel(sc.fx[1], f * dx / rr);  // j sits at +x of i: pushed towards +x
          expect_rel(std::hypot(sc.fx[0], sc.fy[0]), f);
          EXPECT_GT(sc.fx[1], 0.0);
          EXPECT_EQ(sc.fx[0], -sc.fx[1]);
          EXPECT_EQ(sc.fy[0], -sc.fy[1]);
          if (th == 0.0) {
            EXPECT_EQ(sc.fy[1], 0.0);
          } else {
            expect_rel(sc.fy[1], f * dy / rr);
          }
        }
      }
    }
  }
}

TEST(PairForces, RepulsionAcrossPeriodicBoundary) {
  const double L = 18.0;
  for (double a : kExponents) {
    for (const auto& kinds : kKinds) {
      // Not a structured binding: clang 14 (the TSan build) cannot capture one in a lambda.
      const auto si = kinds.first, sj = kinds.second;
      SCOPED_TRACE(testing::Message() << "a=" << a << " si=" << si << " sj=" << sj);
      const double sigma = kRadius[si] + kRadius[sj];
      auto on_0 = [&](double x0, double x1, double y0, double y1) {
        Scene sc(si, sj, x0, x1, y0, y1);
        sc.forces(a, false);
        EXPECT_EQ(sc.fx[1], -sc.fx[0]);
        EXPECT_EQ(sc.fy[1], -sc.fy[0]);
        return std::pair{sc.fx[0], sc.fy[0]};
      };
      // Across x: i at 0.1, j at L - 0.3 (0.4 to the left of i through the boundary).
      const auto edge = on_0(0.1, L - 0.3, 5.0, 5.0), mid = on_0(9.1, 8.7, 5.0, 5.0);
      expect_rel(edge.first, expected_force(a, si, sj, sigma - 0.4));
      expect_rel(edge.first, mid.first);
      EXPECT_GT(edge.first, 0.0);  // i is pushed away from j, i.e. towards +x
      EXPECT_EQ(edge.second, 0.0);
      // Across the corner: i at (0.1, 0.2), j at (L - 0.2, L - 0.1).
      const auto corner = on_0(0.1, L - 0.2, 0.2, L - 0.1), cmid = on_0(9.1, 8.8, 9.2, 8.9);
      expect_rel(corner.first, cmid.first);
      expect_rel(corner.second, cmid.second);
      EXPECT_GT(corner.first, 0.0);
      EXPECT_GT(corner.second, 0.0);
      expect_rel(std::hypot(corner.first, corner.second),
                 expected_force(a, si, sj, sigma - 0.3 * std::sqrt(2.0)));
    }
  }
}

// R_i + R_j exactly as the engine computes it (for geometry that must hit it to the bit).
double engine_sigma(int si, int sj) { return DiskSpecies(kRatio, kC, 0.0, 0.0).pair(si, sj).sigma; }

// 2. Bridges on: net force and potential.
TEST(PairForces, BridgeOnOverlappingAndStretched) {
  for (double a : kExponents) {
    for (auto [si, sj] : kKinds) {
      SCOPED_TRACE(testing::Message() << "a=" << a << " si=" << si << " sj=" << sj);
      const double sigma = engine_sigma(si, sj), eps = 0.01;
      {  // overlapping: a bridge forms at once and pulls while the disks overlap
        Scene sc(si, sj, 9.0, 9.0 + sigma - 0.01, 4.0, 4.0, eps);
        const double delta = sigma - (sc.x[1] - sc.x[0]);
        const PairForceSums sums = sc.forces(a, true, true, true);
        expect_rel(sc.fx[1], expected_force(a, si, sj, delta) - 1.0);
        EXPECT_EQ(sc.fx[0], -sc.fx[1]);
        EXPECT_EQ(sums.formed, 1u);
        EXPECT_EQ(sc.list.bridge_count(), 1);
        expect_rel(sums.potential, expected_energy(a, si, sj, delta) - delta);
        expect_rel(sums.max_overlap, delta / sigma);
        // bridges off: repulsion and its potential only
        expect_rel(sc.forces(a, false, true, true).potential, expected_energy(a, si, sj, delta));
        expect_rel(sc.fx[1], expected_force(a, si, sj, delta));
      }
      {  // separated by s in (0, s_c] with a live bridge: pure attraction F_c = 1
        Scene sc(si, sj, 9.0, 9.0 + sigma + 0.5 * eps, 4.0, 4.0, eps);
        const double gap = (sc.x[1] - sc.x[0]) - sigma;
        PairForceSums sums = sc.forces(a, true, true, true);  // no bridge yet: nothing
        EXPECT_EQ(sc.fx[1], 0.0);
        EXPECT_EQ(sums.potential, 0.0);
        EXPECT_EQ(sums.formed, 0u);
        sc.list.set_bridges({{0, 1}}, sc.id);
        sums = sc.forces(a, true, true, true);
        expect_rel(sc.fx[1], -1.0);  // j pulled back towards i (-x)
        EXPECT_EQ(sc.fx[0], -sc.fx[1]);
        EXPECT_EQ(sc.fy[1], 0.0);
        EXPECT_DOUBLE_EQ(sums.potential, kCapillaryForce * gap);
        EXPECT_EQ(sums.formed + sums.ruptures, 0u);
        EXPECT_EQ(sums.max_overlap, 0.0);
        EXPECT_EQ(sc.list.bridge_count(), 1);
      }
    }
  }
}

// Largest x1 with (x1 - x0) - sigma <= s, i.e. the engine's surface separation just <= s.
double x_at_gap(double x0, double sigma, double s) {
  double x1 = x0 + sigma + s;
  const double inf = std::numeric_limits<double>::infinity();
  while ((x1 - x0) - sigma > s) x1 = std::nextafter(x1, -inf);
  while ((std::nextafter(x1, inf) - x0) - sigma <= s) x1 = std::nextafter(x1, inf);
  return x1;
}

// 3. The state machine through the list, with commit.
TEST(PairForces, BridgeStateMachine) {
  // 2^-7: a dyadic s_c that the separation can hit exactly (0.01 and 1e-4 cannot be hit).
  for (double eps : {0.01, 1e-4, 0.0078125}) {
    for (auto [si, sj] : kKinds) {
      for (double a : kExponents) {
        SCOPED_TRACE(testing::Message()
                     << "eps=" << eps << " si=" << si << " sj=" << sj << " a=" << a);
        const double x0 = 0.0625;  // chosen so that x0 + sigma - x0 == sigma exactly
        const double sigma = engine_sigma(si, sj);
        ASSERT_EQ((x0 + sigma) - x0, sigma);
        Scene sc(si, sj, x0, x0 + sigma + 5 * eps + 0.02, 3.0, 3.0, eps);
        // Move j to x1, rebuild carrying the flags, evaluate with commit, and check the
        // transitions counted, the bridges left and the force on j (0 = exactly zero).
        auto step = [&](double x1, unsigned formed, unsigned ruptures, int bridges, double f1,
                        double tol = 1e-12) {
          sc.x[1] = x1;
          sc.rebuild(true);
          const PairForceSums sums = sc.forces(a, true, true);
          EXPECT_EQ(sums.formed, formed);
          EXPECT_EQ(sums.ruptures, ruptures);
          EXPECT_EQ(sc.list.bridge_count(), bridges);
          EXPECT_EQ(sc.fx[0], -sc.fx[1]);
          // expect_rel with want = 0 demands an exact zero
          expect_rel(sc.fx[1], f1, tol);
        };
        step(sc.x[1], 0, 0, 0, 0.0);      // apart: no bridge, no force
        step(x0 + sigma, 1, 0, 1, -1.0);  // exactly touching: formed; delta = 0, the bridge alone
        const double below = std::nextafter(x0 + sigma, 0.0) - 1e-9;  // slightly overlapping
        step(below, 0, 0, 1, expected_force(a, si, sj, sigma - (below - x0)) - 1.0, 1e-9);
        const double at_sc = x_at_gap(x0, sigma, eps);
        if (eps == 0.0078125) {
          ASSERT_EQ((at_sc - x0) - sigma, eps);
        }
        step(at_sc, 0, 0, 1, -1.0);                      // s = s_c: still held
        step(std::nextafter(at_sc, 1e9), 0, 1, 0, 0.0);  // s just above s_c: ruptured
        step(x0 + sigma + 0.5 * eps, 0, 0, 0, 0.0);      // back within s_c: no re-forming
        step(x0 + sigma, 1, 0, 1, -1.0);                 // touch again: formed again
      }
    }
  }
}

TEST(PairForces, NoCommitLeavesFlagsAlone) {
  const double eps = 0.01, sigma = engine_sigma(0, 1);
  Scene sc(0, 1, 9.0, 9.0 + sigma - 0.01, 3.0, 3.0, eps);
  PairForceSums sums = sc.forces(0.5, true, false);  // touching, commit off
  EXPECT_EQ(sums.formed, 1u);                        // the transition is reported ...
  expect_rel(sc.fx[1], expected_force(0.5, 0, 1, sigma - (sc.x[1] - sc.x[0])) - 1.0);
  EXPECT_EQ(sc.list.bridge_count(), 0);  // ... but not written
  sc.list.set_bridges({{0, 1}}, sc.id);
  sc.x[1] = 9.0 + sigma + 2 * eps;  // beyond s_c
  sums = sc.forces(0.5, true, false);
  EXPECT_EQ(sums.ruptures, 1u);
  EXPECT_EQ(sc.fx[1], 0.0);
  EXPECT_EQ(sc.list.bridge_count(), 1);
  sc.forces(0.5, false, true);  // bridges off: commit must not touch the flags either
  EXPECT_EQ(sc.list.bridge_count(), 1);
  EXPECT_THROW(sc.forces(1.0, true), std::invalid_argument);  // only a = 1/2 and 3/2 exist
}

// 4./5. Many disks (random_disks.h).

TEST(PairForces, ListMatchesBruteForceAndPermutation) {
  const ManyDisks m(20240611);
  const Config& c = m.c;
  const int n = static_cast<int>(c.x.size());
  const auto table = to_ids(m.bridged, c.id);
  ASSERT_GT(m.bridged.size(), 100u);
  // Permutation: slot k of the permuted copy holds disk perm[k].
  Rng rng(7);
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  for (int k = n - 1; k > 0; --k) std::swap(perm[k], perm[rng.next() % (k + 1)]);
  Config p;
  for (int k : perm) {
    p.x.push_back(c.x[k]);
    p.y.push_back(c.y[k]);
    p.species.push_back(c.species[k]);
    p.id.push_back(c.id[k]);
  }
  for (double a : kExponents) {
    for (bool bridges : {true, false}) {
      for (double scale : {1.0, 0.9}) {  // 0.9: radii shrunk as during inflation
        SCOPED_TRACE(testing::Message()
                     << "a=" << a << " bridges=" << bridges << " scale=" << scale);
        std::vector<double> bfx, bfy, fx(n), fy(n), pfx(n), pfy(n);
        const PairForceSums ref = brute_force_pair_forces(
            a, c.x, c.y, bfx, bfy, c.species, m.bridged, m.box, m.sp, m.br, bridges, scale);
        NeighbourList list = m.list_for(c), plist = m.list_for(p);
        PairForceOptions o;
        o.bridges = bridges;
        o.commit = false;
        o.energy = true;
        o.radius_scale = scale;
        const PairForceSums got = pair_forces(a, c.x, c.y, fx, fy, list, m.box, m.sp, m.br, o);
        const PairForceSums pgot = pair_forces(a, p.x, p.y, pfx, pfy, plist, m.box, m.sp, m.br, o);
        EXPECT_EQ(list.bridge_table(c.id), table);  // commit = false left the flags alone
        EXPECT_EQ(plist.bridge_table(p.id), table);
        double worst = 0, pworst = 0, fmax = 0;
        for (int i = 0; i < n; ++i) {
          worst = std::max({worst, std::abs(fx[i] - bfx[i]), std::abs(fy[i] - bfy[i])});
          fmax = std::max(fmax, std::abs(bfx[i]));
        }
        for (int k = 0; k < n; ++k) {
          pworst =
              std::max({pworst, std::abs(pfx[k] - fx[perm[k]]), std::abs(pfy[k] - fy[perm[k]])});
        }
        EXPECT_LT(worst, 1e-12) << "largest force " << fmax;
        EXPECT_LT(pworst, 1e-12);
        EXPECT_GT(fmax, 1.0);  // the configuration does carry real contacts
        for (const PairForceSums* g : {&got, &pgot}) {
          EXPECT_EQ(g->formed, ref.formed);
          EXPECT_EQ(g->ruptures, ref.ruptures);
          EXPECT_EQ(g->max_overlap, ref.max_overlap);
          expect_rel(g->potential, ref.potential);
        }
        if (bridges) {
          EXPECT_GT(ref.formed, 0u);
          EXPECT_GT(ref.ruptures, 0u);
        }
        if (!bridges || scale != 1.0) continue;
        // Commit: both orderings must arrive at the same bridge set, the one Eq. (1) predicts.
        std::vector<std::pair<int, int>> after;
        for (int i = 0; i < n; ++i) {
          for (int j = i + 1; j < n; ++j) {
            const double dx = m.box.min_image(c.x[j] - c.x[i]);
            const double dy = m.box.min_image(c.y[j] - c.y[i]);
            const double r2 = dx * dx + dy * dy,
                         sigma = m.sp.pair(c.species[i], c.species[j]).sigma;
            const bool was =
                std::binary_search(m.bridged.begin(), m.bridged.end(), std::pair{i, j});
            if (was ? std::sqrt(r2) - sigma <= m.eps : r2 <= sigma * sigma)
              after.emplace_back(i, j);
          }
        }
        o.commit = true;
        pair_forces(a, c.x, c.y, fx, fy, list, m.box, m.sp, m.br, o);
        pair_forces(a, p.x, p.y, pfx, pfy, plist, m.box, m.sp, m.br, o);
        EXPECT_EQ(list.bridge_table(c.id), to_ids(after, c.id));
        EXPECT_EQ(plist.bridge_table(p.id), to_ids(after, c.id));
      }
    }
  }
}

// numerics.threads splits the rows into parts whose forces are summed in part order: the
// forces agree with the serial loop to rounding, every count, the largest overlap and the
// committed bridges agree exactly, and the same split always gives the same bits.
TEST(PairForces, ThreadedLoopAgreesWithSerialAndRepeatsItself) {
  const ManyDisks m(20240611);
  const Config& c = m.c;
  const int n = static_cast<int>(c.x.size());
  for (double a : kExponents) {
    for (int parts : {2, 3, 7}) {
      SCOPED_TRACE(testing::Message() << "a=" << a << " parts=" << parts);
      NeighbourList serial = m.list_for(c), threaded = m.list_for(c), again = m.list_for(c);
      std::vector<double> sx(n), sy(n), tx(n), ty(n), ax(n), ay(n);
      PairForceOptions o;
      o.bridges = true;
      o.commit = true;
      const PairForceSums s = pair_forces(a, c.x, c.y, sx, sy, serial, m.box, m.sp, m.br, o);
      o.threads = parts;
      const PairForceSums t = pair_forces(a, c.x, c.y, tx, ty, threaded, m.box, m.sp, m.br, o);
      const PairForceSums u = pair_forces(a, c.x, c.y, ax, ay, again, m.box, m.sp, m.br, o);
      double worst = 0, fmax = 0;
      for (int i = 0; i < n; ++i) {
        worst = std::max({worst, std::abs(tx[i] - sx[i]), std::abs(ty[i] - sy[i])});
        fmax = std::max(fmax, std::abs(sx[i]));
      }
      EXPECT_GT(fmax, 1.0);
      EXPECT_LT(worst, 1e-12 * fmax);
      EXPECT_EQ(t.formed, s.formed);
      EXPECT_EQ(t.ruptures, s.ruptures);
      EXPECT_GT(s.formed + s.ruptures, 0u);
      EXPECT_EQ(t.max_overlap, s.max_overlap);
      expect_rel(t.bridge_loss, s.bridge_loss);
      EXPECT_EQ(threaded.bridge_table(c.id), serial.bridge_table(c.id));
      EXPECT_EQ(std::memcmp(ax.data(), tx.data(), n * sizeof(double)), 0);
      EXPECT_EQ(std::memcmp(ay.data(), ty.data(), n * sizeof(double)), 0);
      EXPECT_EQ(std::memcmp(&u.bridge_loss, &t.bridge_loss, sizeof(double)), 0);
    }
  }
}

TEST(PairForces, TotalForceVanishes) {
  const ManyDisks m(4242);
  const int n = static_cast<int>(m.c.x.size());
  const auto contacts = brute_force_pairs(m.c.x, m.c.y, m.c.species, m.box, m.sp).size();
  ASSERT_GT(contacts, 100u);
  for (double a : kExponents) {
    NeighbourList list = m.list_for(m.c);
    std::vector<double> fx(n), fy(n);
    pair_forces(a, m.c.x, m.c.y, fx, fy, list, m.box, m.sp, m.br, PairForceOptions{});
    double sx = 0, sy = 0, mag = 0;
    for (int i = 0; i < n; ++i) {
      sx += fx[i];
      sy += fy[i];
      mag += std::abs(fx[i]) + std::abs(fy[i]);
    }
    EXPECT_GT(mag, 10.0);
    EXPECT_NEAR(sx, 0.0, 1e-12 * contacts);
    EXPECT_NEAR(sy, 0.0, 1e-12 * contacts);
  }
}

}  // namespace
}  // namespace wetsim
