// The full-list pair kernel (forces/full_pair_kernel.h): the full list holds every pair of the
// half list twice, in order; the kernel's forces equal the half loop's to rounding and its
// bridge decisions, counts, energy booked and events equal them exactly; the AVX-512 and AVX2
// lanes give the scalar build's bits; the forces do not depend on the number of threads; and the
// kernel follows the half list when that is rebuilt or given new bridges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "forces/full_pair_kernel.h"
#include "forces/pair_forces.h"
#include "neighbours/full_list.h"
#include "random_disks.h"

namespace wetsim {
namespace {

using random_disks::ManyDisks;

const double kExponents[2] = {0.5, 1.5};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool same_event(const BridgeEvent& a, const BridgeEvent& b) {
  return a.i == b.i && a.j == b.j && a.kind == b.kind && a.ruptured == b.ruptured &&
         std::memcmp(&a.s, &b.s, sizeof(double)) == 0;
}

void expect_same_events(const BridgeEvents& a, const BridgeEvents& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t e = 0; e < a.size(); ++e) {
    EXPECT_TRUE(same_event(a[e], b[e])) << "event " << e << ": (" << a[e].i << ", " << a[e].j
                                        << ") against (" << b[e].i << ", " << b[e].j << ")";
  }
}

struct Evaluation {  // one evaluation of the full kernel on a fresh copy of the packing's lists
  NeighbourList half;
  FullNeighbourList full;
  std::vector<double> fx, fy;
  BridgeEvents events;
  PairForceSums sums;
};

Evaluation run_full(const ManyDisks& m, double a, bool bridges, double scale, int threads,
                    PairKernelLanes lanes) {
  Evaluation r;
  r.half = m.list_for(m.c);
  const std::size_t n = m.c.x.size();
  r.fx.assign(n, 7.0);  // garbage: the kernel must overwrite
  r.fy.assign(n, -7.0);
  PairForceOptions o;
  o.bridges = bridges;
  o.radius_scale = scale;
  o.threads = threads;
  o.events = &r.events;
  r.sums =
      full_pair_forces(a, m.c.x, m.c.y, r.fx, r.fy, r.full, r.half, m.box, m.sp, m.br, o, lanes);
  return r;
}

TEST(FullList, HoldsEveryPairTwiceLowerPartnersFirst) {
  const ManyDisks m(20240611);
  const NeighbourList half = m.list_for(m.c);
  FullNeighbourList full;
  full.sync(half);
  const std::size_t n = m.c.x.size();
  ASSERT_EQ(full.rows(), n);
  EXPECT_EQ(full.size(), 2 * half.size());
  std::size_t bridged = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t b = full.row_start()[i], u = full.upper_start()[i], e = full.row_end()[i];
    ASSERT_LE(b, u);
    ASSERT_LE(u, e);
    // Rows start on lane-group boundaries and never share a group.
    EXPECT_EQ(b % FullNeighbourList::kGroup, 0u);
    if (i + 1 < n) EXPECT_LE(e, full.row_start()[i + 1]);
    // The upper part is the half list's row, slot for slot.
    ASSERT_EQ(e - u, half.row_start()[i + 1] - half.row_start()[i]);
    for (std::uint32_t k = u; k < e; ++k) {
      const std::uint32_t h = half.row_start()[i] + (k - u);
      EXPECT_EQ(full.half_slot()[k], h);
      EXPECT_EQ(full.partner()[k], half.partner()[h]);
      EXPECT_EQ(full.kind()[k], half.kind()[h]);
      EXPECT_EQ(full.bridge()[k], half.bridge()[h]);
    }
    // The lower part: ascending partners below i, each naming its pair in row j of the half list.
    for (std::uint32_t k = b; k < u; ++k) {
      const std::int32_t j = full.partner()[k];
      EXPECT_LT(j, static_cast<std::int32_t>(i));
      if (k > b) EXPECT_LT(full.partner()[k - 1], j);
      const std::uint32_t h = full.half_slot()[k];
      ASSERT_GE(h, half.row_start()[j]);
      ASSERT_LT(h, half.row_start()[j + 1]);
      EXPECT_EQ(half.partner()[h], static_cast<std::int32_t>(i));
      EXPECT_EQ(full.kind()[k], half.kind()[h]);
      EXPECT_EQ(full.bridge()[k], half.bridge()[h]);
      bridged += full.bridge()[k];
    }
  }
  EXPECT_EQ(static_cast<std::int64_t>(bridged), half.bridge_count());
  EXPECT_GT(bridged, 100u);
}

// The same physics as the half loop: forces to rounding, and every bridge decision, count,
// largest overlap, energy booked and event exactly (the upper copies book them in row order).
TEST(FullPairKernel, AgreesWithTheHalfLoop) {
  const ManyDisks m(20240611);
  const std::size_t n = m.c.x.size();
  for (double a : kExponents) {
    for (bool bridges : {true, false}) {
      for (double scale : {1.0, 0.9}) {
        SCOPED_TRACE(testing::Message()
                     << "a=" << a << " bridges=" << bridges << " scale=" << scale);
        NeighbourList half = m.list_for(m.c);
        std::vector<double> hx(n), hy(n);
        BridgeEvents half_events;
        PairForceOptions o;
        o.bridges = bridges;
        o.radius_scale = scale;
        o.events = &half_events;
        const PairForceSums hs = pair_forces(a, m.c.x, m.c.y, hx, hy, half, m.box, m.sp, m.br, o);
        const Evaluation f = run_full(m, a, bridges, scale, 1, pair_kernel_lanes());
        double worst = 0, fmax = 0, sum_x = 0, sum_y = 0;
        for (std::size_t i = 0; i < n; ++i) {
          worst = std::max({worst, std::abs(f.fx[i] - hx[i]), std::abs(f.fy[i] - hy[i])});
          fmax = std::max(fmax, std::abs(hx[i]));
          sum_x += f.fx[i];
          sum_y += f.fy[i];
        }
        EXPECT_GT(fmax, 1.0);
        EXPECT_LT(worst, 1e-12 * fmax);
        EXPECT_LT(std::abs(sum_x) + std::abs(sum_y), 1e-11 * fmax);  // Newton's third law
        EXPECT_EQ(f.sums.formed, hs.formed);
        EXPECT_EQ(f.sums.ruptures, hs.ruptures);
        EXPECT_EQ(f.sums.max_overlap, hs.max_overlap);
        EXPECT_EQ(std::memcmp(&f.sums.bridge_loss, &hs.bridge_loss, sizeof(double)), 0);
        EXPECT_EQ(f.half.bridge(), half.bridge());
        expect_same_events(f.events, half_events);
        if (bridges) {
          EXPECT_GT(hs.formed, 0u);
          EXPECT_GT(hs.ruptures, 0u);
        }
        // Both copies of each pair hold the committed decision.
        FullNeighbourList fresh;
        fresh.sync(f.half);
        auto& used = const_cast<FullNeighbourList&>(f.full);
        for (std::size_t i = 0; i < used.rows(); ++i) {
          for (std::uint32_t k = used.row_start()[i]; k < used.row_end()[i]; ++k) {
            ASSERT_EQ(fresh.bridge()[k], used.bridge()[k]) << "row " << i << " entry " << k;
          }
        }
      }
    }
  }
}

// One binary, three builds of the rows: where the CPU has them, the AVX-512 and AVX2 lanes must
// give the scalar build's bits (no fused multiply-add, the same lane sums, the same lanes left
// out).
TEST(FullPairKernel, SimdLanesGiveTheScalarBits) {
  ASSERT_TRUE(cpu_has_lanes(PairKernelLanes::kAvx512) && cpu_has_lanes(PairKernelLanes::kAvx2))
      << "this CPU lacks AVX-512 or AVX2: those lanes cannot be compared with the scalar build "
         "here";
  for (std::uint64_t seed : {20240611u, 4242u, 99u}) {
    const ManyDisks m(seed);
    for (double a : kExponents) {
      for (bool bridges : {true, false}) {
        for (double scale : {1.0, 0.9}) {
          const Evaluation s = run_full(m, a, bridges, scale, 1, PairKernelLanes::kScalar);
          for (PairKernelLanes lanes : {PairKernelLanes::kAvx512, PairKernelLanes::kAvx2}) {
            SCOPED_TRACE(testing::Message() << lanes_name(lanes) << " seed=" << seed << " a=" << a
                                            << " bridges=" << bridges << " scale=" << scale);
            const Evaluation v = run_full(m, a, bridges, scale, 1, lanes);
            EXPECT_TRUE(same_bits(s.fx, v.fx));
            EXPECT_TRUE(same_bits(s.fy, v.fy));
            EXPECT_EQ(s.half.bridge(), v.half.bridge());
            EXPECT_EQ(s.sums.formed, v.sums.formed);
            EXPECT_EQ(s.sums.ruptures, v.sums.ruptures);
            EXPECT_EQ(s.sums.max_overlap, v.sums.max_overlap);
            EXPECT_EQ(std::memcmp(&s.sums.bridge_loss, &v.sums.bridge_loss, sizeof(double)), 0);
            expect_same_events(s.events, v.events);
          }
        }
      }
    }
  }
}

// Rows longer than eight entries use a lane twice (entries e and e + 8): a dense packing with a
// large skin has them, and every build must still agree.
TEST(FullPairKernel, LongRowsReuseLanesInOrder) {
  ManyDisks m(77);
  m.sp = DiskSpecies(random_disks::kRatio, random_disks::kC, m.eps, 1.5);
  const NeighbourList half = m.list_for(m.c);
  FullNeighbourList full;
  full.sync(half);
  std::uint32_t longest = 0;
  for (std::size_t i = 0; i < full.rows(); ++i) {
    longest = std::max(longest, full.row_end()[i] - full.row_start()[i]);
  }
  ASSERT_GT(longest, 16u);
  const Evaluation s = run_full(m, 0.5, true, 1.0, 1, PairKernelLanes::kScalar);
  for (PairKernelLanes lanes : {PairKernelLanes::kAvx512, PairKernelLanes::kAvx2}) {
    SCOPED_TRACE(lanes_name(lanes));
    const Evaluation v = run_full(m, 0.5, true, 1.0, 1, lanes);
    EXPECT_TRUE(same_bits(s.fx, v.fx));
    EXPECT_TRUE(same_bits(s.fy, v.fy));
    expect_same_events(s.events, v.events);
  }
}

// Rows are independent: a row's force is the same sum whatever the split into parts.
TEST(FullPairKernel, ForcesDoNotDependOnThreads) {
  const ManyDisks m(20240611);
  for (double a : kExponents) {
    const Evaluation one = run_full(m, a, true, 1.0, 1, pair_kernel_lanes());
    for (int parts : {2, 3, 7}) {
      SCOPED_TRACE(testing::Message() << "a=" << a << " parts=" << parts);
      const Evaluation t = run_full(m, a, true, 1.0, parts, pair_kernel_lanes());
      EXPECT_TRUE(same_bits(one.fx, t.fx));
      EXPECT_TRUE(same_bits(one.fy, t.fy));
      EXPECT_EQ(one.half.bridge(), t.half.bridge());
      EXPECT_EQ(one.sums.formed, t.sums.formed);
      EXPECT_EQ(one.sums.ruptures, t.sums.ruptures);
      expect_same_events(one.events, t.events);
    }
  }
}

// The full list is derived state: new bridges set on the half list (as a resume does), or a
// rebuild, must reach the kernel's next evaluation.
TEST(FullPairKernel, FollowsTheHalfListWhenItChanges) {
  const ManyDisks m(20240611);
  const std::size_t n = m.c.x.size();
  for (double a : kExponents) {
    SCOPED_TRACE(testing::Message() << "a=" << a);
    NeighbourList half = m.list_for(m.c), reference = m.list_for(m.c);
    FullNeighbourList full;
    std::vector<double> fx(n), fy(n), rx(n), ry(n);
    PairForceOptions o;
    full_pair_forces(a, m.c.x, m.c.y, fx, fy, full, half, m.box, m.sp, m.br, o);
    // Every bridge removed behind the kernel's back, on both lists.
    half.set_bridges({}, m.c.id);
    reference.set_bridges({}, m.c.id);
    const PairForceSums got =
        full_pair_forces(a, m.c.x, m.c.y, fx, fy, full, half, m.box, m.sp, m.br, o);
    const PairForceSums want =
        pair_forces(a, m.c.x, m.c.y, rx, ry, reference, m.box, m.sp, m.br, o);
    EXPECT_EQ(got.ruptures, 0u);
    EXPECT_EQ(got.formed, want.formed);
    EXPECT_GT(want.formed, 0u);
    EXPECT_EQ(half.bridge(), reference.bridge());
    // A rebuild from the same positions, carrying the bridges.
    half.rebuild(m.c.x, m.c.y, m.c.species, m.box, m.sp, true);
    reference.rebuild(m.c.x, m.c.y, m.c.species, m.box, m.sp, true);
    full_pair_forces(a, m.c.x, m.c.y, fx, fy, full, half, m.box, m.sp, m.br, o);
    pair_forces(a, m.c.x, m.c.y, rx, ry, reference, m.box, m.sp, m.br, o);
    EXPECT_EQ(half.bridge(), reference.bridge());
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
      worst = std::max({worst, std::abs(fx[i] - rx[i]), std::abs(fy[i] - ry[i])});
    }
    EXPECT_LT(worst, 1e-10);
  }
}

TEST(FullPairKernel, RefusesWhatItDoesNotDo) {
  const ManyDisks m(4242);
  NeighbourList half = m.list_for(m.c);
  FullNeighbourList full;
  std::vector<double> fx(m.c.x.size()), fy(m.c.x.size());
  PairForceOptions o;
  EXPECT_THROW(full_pair_forces(1.0, m.c.x, m.c.y, fx, fy, full, half, m.box, m.sp, m.br, o),
               std::invalid_argument);
  o.energy = true;
  EXPECT_THROW(full_pair_forces(0.5, m.c.x, m.c.y, fx, fy, full, half, m.box, m.sp, m.br, o),
               std::invalid_argument);
  o.energy = false;
  o.commit = false;
  EXPECT_THROW(full_pair_forces(0.5, m.c.x, m.c.y, fx, fy, full, half, m.box, m.sp, m.br, o),
               std::invalid_argument);
}

}  // namespace
}  // namespace wetsim
