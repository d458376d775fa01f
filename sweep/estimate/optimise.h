// The two optimisers the threshold fit needs, on functions of one parameter: a grid then
// golden section, and the crossing of a level.
#pragma once

#include <functional>

namespace wetsweep {

// Maximises f over [a, b] by a grid of n points, then `refine` golden-section steps around
// the best; *where receives the maximiser.
double maximise(const std::function<double(double)>& f, double a, double b, int n, int refine,
                double* where);

// Where f (decreasing away from x0 in direction dir) falls below `level`: bisection between x0
// and the first of x0 + dir * step * 2^k that is below, to 2^-halvings of that bracket; +-inf
// if none within 2^12 steps.
double crossing(const std::function<double(double)>& f, double x0, double dir, double step,
                double level, int halvings = 26);

}  // namespace wetsweep
