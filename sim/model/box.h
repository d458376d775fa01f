// Square periodic box of side L (docs/architecture.md, "The model"): minimum image and wrapping.
#pragma once

#include <cmath>

namespace wetsim {

class Box {
 public:
  explicit Box(double L = 1.0) : L_(L), half_(0.5 * L), inv_L_(1.0 / L) {}
  double L() const { return L_; }
  double inv_L() const { return inv_L_; }

  // Minimum image of a separation component. Valid for |d| < 1.5 L, which holds between
  // neighbour-list rebuilds because positions are wrapped at every rebuild.
  // Written as two selects, not branches (the list build meets both signs at random near the
  // boundary); subtracting 0.0 or -L gives the same bits as returning d or d + L.
  double min_image(double d) const {
    d -= d > half_ ? L_ : 0.0;
    return d - (d < -half_ ? -L_ : 0.0);
  }

  // Wraps x into [0, L) and returns the number of box lengths removed.
  int wrap(double& x) const {
    const double n = std::floor(x * inv_L_);
    x -= n * L_;
    if (x >= L_) {  // x just below a multiple of L can round up to L itself
      x -= L_;
      return static_cast<int>(n) + 1;
    }
    return static_cast<int>(n);
  }

 private:
  double L_, half_, inv_L_;
};

}  // namespace wetsim
