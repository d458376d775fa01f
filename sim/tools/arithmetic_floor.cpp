#include "tools/arithmetic_floor.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "forces/full_pair_kernel.h"
#include "state/rng.h"

namespace wetsim {
namespace floor_kernels {

double scalar_law(const double* r2, int groups, long reps) {
  double acc[4] = {0, 0, 0, 0};  // four accumulators: no add chain
  const int n = 8 * groups;
  for (long k = 0; k < reps; ++k) {
    for (int p = 0; p + 3 < n; p += 4) {
      for (int q = 0; q < 4; ++q) {
        const double r = std::sqrt(r2[p + q]);
        acc[q] += kC * std::sqrt(kSigma - r) / r;
      }
    }
  }
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

}  // namespace floor_kernels

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kGroups = 256;  // 2048 lanes: 16 KB of r^2, all in L1

struct Measurement {
  const char* what;
  const char* unit;
  double lanes;                      // per unit, for the per-lane column (0: none)
  std::function<double(long)> pass;  // runs `reps` passes, returns the checksum
  long reps = 1;
  double best_ns = std::numeric_limits<double>::infinity();
};

double seconds_of(Measurement& m) {
  const auto t0 = Clock::now();
  volatile double sink = m.pass(m.reps);
  (void)sink;
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int arithmetic_floor(const ArithmeticFloorOptions& opt) {
  Rng rng(12345);
  std::vector<double> r2(8 * kGroups), x(1024), y(1024);  // x, y: 16 KB, as L = 40's disks
  std::vector<int> partner(8 * kGroups);
  for (double& v : r2) v = 0.8 + 0.2 * rng.uniform();
  for (std::size_t k = 0; k < x.size(); ++k) {
    x[k] = 0.45 + 0.1 * rng.uniform();
    y[k] = 0.45 + 0.1 * rng.uniform();
  }
  // Partners as a row of a spatially sorted list has them: near the row's own index.
  for (int g = 0; g < kGroups; ++g) {
    for (int l = 0; l < 8; ++l) {
      partner[8 * g + l] = std::min<int>(1023, 4 * g + static_cast<int>(32 * rng.uniform()));
    }
  }
  const bool avx512 = cpu_has_lanes(PairKernelLanes::kAvx512);
  std::vector<Measurement> ms;
  ms.push_back({"scalar: sqrt, C sqrt(sigma - r), / r", "pair", 1,
                [&](long reps) { return floor_kernels::scalar_law(r2.data(), kGroups, reps); }});
  if (avx512) {
    ms.push_back({"AVX-512: the same on 8 lanes", "group", 8,
                  [&](long reps) { return floor_kernels::avx512_law(r2.data(), kGroups, reps); }});
    ms.push_back({"AVX-512: gather x and y of 8 partners", "group", 0, [&](long reps) {
                    return floor_kernels::avx512_gathers(partner.data(), x.data(), y.data(),
                                                         kGroups, reps);
                  }});
    struct Variant {
      const char* what;
      bool interleaved;
      int lanes;
    };
    // A full row at L = 40 holds 4.6 entries on average: most rows are one group, 5 lanes used.
    for (const Variant v : {Variant{"AVX-512: gathers and law, one by one", false, 8},
                            Variant{"AVX-512: the same, two interleaved", true, 8},
                            Variant{"AVX-512: the same, 5 of 8 lanes gathered", false, 5}}) {
      ms.push_back({v.what, "group", 8, [&, v](long reps) {
                      return floor_kernels::avx512_gathers_and_law(partner.data(), x.data(),
                                                                   y.data(), kGroups, reps,
                                                                   v.interleaved, v.lanes);
                    }});
    }
  }
  // Calibrate each to about opt.seconds, then time them in turns and keep the best.
  for (Measurement& m : ms) {
    while (seconds_of(m) < 0.05 * opt.seconds && m.reps < (1L << 40)) m.reps *= 4;
    m.reps = std::max(1L, static_cast<long>(m.reps * opt.seconds / std::max(1e-9, seconds_of(m))));
  }
  for (int k = 0; k < opt.repeats; ++k) {
    for (Measurement& m : ms) {
      const double units = static_cast<double>(m.reps) * kGroups * (m.lanes == 1 ? 8 : 1);
      m.best_ns = std::min(m.best_ns, 1e9 * seconds_of(m) / units);
    }
  }
  fmt::print(
      "The a = 1/2 pair law's arithmetic on this CPU (independent data in L1, best of {} "
      "turns of {:g} s)\n",
      opt.repeats, opt.seconds);
  fmt::print("{:<40} {:>6} {:>9} {:>10}\n", "what", "per", "ns", "ns / lane");
  for (const Measurement& m : ms) {
    const std::string per_lane = m.lanes > 1 ? fmt::format("{:.3f}", m.best_ns / m.lanes) : "";
    fmt::print("{:<40} {:>6} {:>9.3f} {:>10}\n", m.what, m.unit, m.best_ns, per_lane);
  }
  if (!avx512) fmt::print("AVX-512: this CPU has none; its rows are not measured\n");
  return 0;
}

}  // namespace wetsim
