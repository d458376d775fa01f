// The bidisperse mixture (docs/architecture.md, "The model"): small and large disks, R_l / R_s =
// radius_ratio, R_s + R_l = D = 1, mass m = pi rho R^2 with rho = 1, and the per-species-pair
// constants of the repulsion (Eq. 2b) precomputed once, as the force loop needs them.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace wetsim {

enum Species : std::uint8_t { kSmall = 0, kLarge = 1 };

struct PairConstants {
  double sigma = 0;      // R_i + R_j: contact distance
  double C_ij = 0;       // C sqrt(R_i R_j / (R_i + R_j))  (Eq. 2b)
  double reach = 0;      // sigma + s_c: farthest a live bridge can stretch
  double list_cut2 = 0;  // (reach + skin)^2: Verlet-list radius squared
};

class DiskSpecies {
 public:
  DiskSpecies(double radius_ratio, double C, double s_c, double skin) {
    radius_[kSmall] = small_radius(radius_ratio);
    radius_[kLarge] = large_radius(radius_ratio);
    for (int s = 0; s < 2; ++s) mass_[s] = std::numbers::pi * radius_[s] * radius_[s];
    for (int a = 0; a < 2; ++a) {
      for (int b = 0; b < 2; ++b) {
        PairConstants& p = pair_[a + b];  // pair index: 0 small-small, 1 mixed, 2 large-large
        p.sigma = radius_[a] + radius_[b];
        p.C_ij = C * std::sqrt(radius_[a] * radius_[b] / p.sigma);
        p.reach = p.sigma + s_c;
        p.list_cut2 = (p.reach + skin) * (p.reach + skin);
      }
    }
  }
  double radius(int s) const { return radius_[s]; }
  double mass(int s) const { return mass_[s]; }
  const PairConstants& pair(int si, int sj) const { return pair_[si + sj]; }
  const PairConstants& pair_by_index(int k) const { return pair_[k]; }
  double max_list_cut() const { return std::sqrt(pair_[2].list_cut2); }
  // Mean disk area of the 1:1 mixture: converts phi to N. It depends on the radius ratio
  // alone, so the disk count needs no force constants.
  double mean_area() const { return mean_area(radius_[kSmall], radius_[kLarge]); }
  static double mean_area(double radius_ratio) {
    return mean_area(small_radius(radius_ratio), large_radius(radius_ratio));
  }

 private:
  static double small_radius(double ratio) { return 1.0 / (1.0 + ratio); }
  static double large_radius(double ratio) { return ratio / (1.0 + ratio); }
  static double mean_area(double r_small, double r_large) {
    return 0.5 * std::numbers::pi * (r_small * r_small + r_large * r_large);
  }

  std::array<double, 2> radius_{}, mass_{};
  std::array<PairConstants, 3> pair_{};
};

}  // namespace wetsim
