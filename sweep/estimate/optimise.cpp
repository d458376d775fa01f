#include "estimate/optimise.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace wetsweep {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kGolden = 0.6180339887498949;
}  // namespace

double maximise(const std::function<double(double)>& f, double a, double b, int n, int refine,
                double* where) {
  double best = -kInf, at = a;
  int k_best = 0;
  for (int k = 0; k < n; ++k) {
    const double x = a + (b - a) * k / (n - 1);
    const double v = f(x);
    if (v > best) best = v, at = x, k_best = k;
  }
  double lo = a + (b - a) * std::max(0, k_best - 1) / (n - 1);
  double hi = a + (b - a) * std::min(n - 1, k_best + 1) / (n - 1);
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < refine; ++i) {
    if (f1 >= f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - kGolden * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + kGolden * (hi - lo), f2 = f(x2);
    }
  }
  for (auto [x, v] : {std::pair{x1, f1}, std::pair{x2, f2}}) {
    if (v > best) best = v, at = x;
  }
  *where = at;
  return best;
}

double crossing(const std::function<double(double)>& f, double x0, double dir, double step,
                double level, int halvings) {
  double inside = x0, outside = x0;
  bool found = false;
  for (int k = 0; k <= 12; ++k) {
    outside = x0 + dir * step * std::ldexp(1.0, k);
    if (f(outside) < level) {
      found = true;
      break;
    }
    inside = outside;
  }
  if (!found) return dir * kInf;
  for (int i = 0; i < halvings; ++i) {
    const double mid = 0.5 * (inside + outside);
    (f(mid) < level ? outside : inside) = mid;
  }
  return 0.5 * (inside + outside);
}

}  // namespace wetsweep
