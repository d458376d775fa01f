// The few optimisers the threshold fit needs, on functions of one or two parameters: a grid
// then golden section, the crossing of a level, and Nelder-Mead for two nuisance parameters.
#pragma once

#include <array>
#include <functional>

namespace wetsweep {

using Point2 = std::array<double, 2>;

// Maximises f over [a, b] by a grid of n points, then `refine` golden-section steps around
// the best; *where receives the maximiser.
double maximise(const std::function<double(double)>& f, double a, double b, int n, int refine,
                double* where);

// Where f (decreasing away from x0 in direction dir) falls below `level`: bisection between x0
// and the first of x0 + dir * step * 2^k that is below, to 2^-halvings of that bracket; +-inf
// if none within 2^12 steps.
double crossing(const std::function<double(double)>& f, double x0, double dir, double step,
                double level, int halvings = 26);

// Maximises f over the box [lo, hi] (each coordinate clamped into it) by Nelder-Mead from x
// with an initial simplex of sides `step`; x receives the maximiser.
double maximise_2d(const std::function<double(const Point2&)>& f, const Point2& lo,
                   const Point2& hi, const Point2& step, Point2& x);

}  // namespace wetsweep
