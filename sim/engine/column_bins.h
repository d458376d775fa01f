// Column bins along x, each spanning the full height (docs/architecture.md, "Observables"; the
// paper's columns where the field is constant). An even number of bins of width ~bin_width, bin k
// centred at x = k w, so that bins sit exactly at x = 0 and x = L/2 where Eq. (6) reads the
// profile: Delta v_y = (v_y(0) - v_y(L/2)) / 2. Bin means are count-weighted over the window.
#pragma once

#include <vector>

#include "state/state.h"

namespace wetsim {

class ColumnBins {
 public:
  ColumnBins(double L, double bin_width);
  int count() const { return n_; }
  double width() const { return w_; }
  std::vector<double> centres() const;
  int bin_of(double x) const;

  // Adds one sample of the disks to both windows; returns this sample's own Delta v_y (NaN
  // if the bin at x = 0 or at L/2 holds no disk in this sample).
  double sample(const State& s, BinSums& a, BinSums* b) const;

  std::vector<double> mean_vy(const BinSums& w) const;  // NaN in a bin never visited
  double delta_vy(const BinSums& w) const;              // Eq. (6) from the window
  std::vector<double> shear_rate(const std::vector<double>& vy) const;  // dv_y/dx, central
  std::vector<double> density(const std::vector<double>& counts, std::uint64_t samples) const;

 private:
  double L_, w_, inv_w_;
  int n_;
  mutable std::vector<double> scratch_vy_, scratch_n_;
};

double kinetic_energy(const State& s, const double* inv_mass);
struct Velocity2 {
  double x = 0, y = 0;
};
Velocity2 centre_of_mass_velocity(const State& s, const double* inv_mass);
// (sum m v)^2 / (2 sum m): the part of the kinetic energy that is motion of the whole packing.
double centre_of_mass_kinetic_energy(const State& s, const double* inv_mass);

}  // namespace wetsim
