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

double maximise_2d(const std::function<double(const Point2&)>& f, const Point2& lo,
                   const Point2& hi, const Point2& step, Point2& x) {
  const auto clamp = [&](Point2 p) {
    for (int d = 0; d < 2; ++d) p[d] = std::clamp(p[d], lo[d], hi[d]);
    return p;
  };
  std::array<Point2, 3> v = {clamp(x), clamp({x[0] + step[0], x[1]}),
                             clamp({x[0], x[1] + step[1]})};
  if (v[1] == v[0]) v[1] = clamp({x[0] - step[0], x[1]});
  if (v[2] == v[0]) v[2] = clamp({x[0], x[1] - step[1]});
  std::array<double, 3> fv;
  for (int i = 0; i < 3; ++i) fv[i] = f(v[i]);
  const auto point = [&](const Point2& a, const Point2& b, double t) {
    return clamp({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
  };
  for (int iter = 0; iter < 80; ++iter) {
    // Order best first.
    std::array<int, 3> o = {0, 1, 2};
    std::sort(o.begin(), o.end(), [&](int a, int b) { return fv[a] > fv[b]; });
    v = {v[o[0]], v[o[1]], v[o[2]]};
    fv = {fv[o[0]], fv[o[1]], fv[o[2]]};
    if (fv[0] - fv[2] < 1e-9 && std::fabs(v[0][0] - v[2][0]) < 1e-6 * step[0] &&
        std::fabs(v[0][1] - v[2][1]) < 1e-6 * step[1]) {
      break;
    }
    const Point2 centre = {0.5 * (v[0][0] + v[1][0]), 0.5 * (v[0][1] + v[1][1])};
    const Point2 r = point(centre, v[2], -1.0);
    const double fr = f(r);
    if (fr > fv[0]) {
      const Point2 e = point(centre, v[2], -2.0);
      const double fe = f(e);
      if (fe > fr) {
        v[2] = e, fv[2] = fe;
      } else {
        v[2] = r, fv[2] = fr;
      }
    } else if (fr > fv[1]) {
      v[2] = r, fv[2] = fr;
    } else {
      const Point2 c = point(centre, v[2], fr > fv[2] ? -0.5 : 0.5);
      const double fc = f(c);
      if (fc > std::max(fr, fv[2])) {
        v[2] = c, fv[2] = fc;
      } else {  // shrink towards the best
        for (int i = 1; i < 3; ++i) {
          v[i] = point(v[0], v[i], 0.5);
          fv[i] = f(v[i]);
        }
      }
    }
  }
  int best = 0;
  for (int i = 1; i < 3; ++i) {
    if (fv[i] > fv[best]) best = i;
  }
  x = v[best];
  return fv[best];
}

}  // namespace wetsweep
