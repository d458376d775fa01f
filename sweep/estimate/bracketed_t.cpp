#include "estimate/bracketed_t.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "estimate/threshold_fit.h"

namespace wetsweep {

BracketedT bracketed_t_interval(const std::vector<SeedBracket>& brackets) {
  BracketedT out;
  std::vector<double> lo, hi;
  for (const SeedBracket& b : brackets) {
    if (!b.two_sided()) continue;
    lo.push_back(b.low);
    hi.push_back(b.high);
  }
  const int n = static_cast<int>(lo.size());
  out.seeds = n;
  if (n < 2) return out;
  out.defined = true;
  // mean -+ c s, s the sample standard deviation: each end is a convex function of the
  // thresholds (a mean plus a norm), so its extreme over the box is at a corner.
  const double c = student_t975(n - 1) / std::sqrt(static_cast<double>(n));
  if (n <= kBracketedTExactSeeds) {
    out.exact = true;
    out.low = std::numeric_limits<double>::infinity();
    out.high = -out.low;
    std::vector<double> x(n);
    for (std::uint32_t corner = 0; corner < (1u << n); ++corner) {
      double sum = 0;
      for (int i = 0; i < n; ++i) {
        x[i] = (corner >> i) & 1u ? hi[i] : lo[i];
        sum += x[i];
      }
      const double mean = sum / n;
      double ss = 0;
      for (double v : x) ss += (v - mean) * (v - mean);
      const double half = c * std::sqrt(ss / (n - 1));
      out.low = std::min(out.low, mean - half);
      out.high = std::max(out.high, mean + half);
    }
    return out;
  }
  // Outer bound: the sample variance is at most the mean square about any fixed centre m, and
  // that is largest, seed by seed, at the bracket end farther from m.
  const double m = 0.5 * (*std::min_element(lo.begin(), lo.end()) +
                          *std::max_element(hi.begin(), hi.end()));
  double ss = 0, sum_lo = 0, sum_hi = 0;
  for (int i = 0; i < n; ++i) {
    const double d = std::max(std::fabs(lo[i] - m), std::fabs(hi[i] - m));
    ss += d * d;
    sum_lo += lo[i];
    sum_hi += hi[i];
  }
  const double half = c * std::sqrt(ss / (n - 1));
  out.low = sum_lo / n - half;
  out.high = sum_hi / n + half;
  return out;
}

}  // namespace wetsweep
