#include "forces/pair_forces.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "forces/half_pair_loop.h"
#include "model/bridge_law.h"
#include "model/repulsion_law.h"

namespace wetsim {
namespace {

template <class Law, bool kBridges>
PairForceSums brute_force(const std::vector<double>& x, const std::vector<double>& y,
                          std::vector<double>& fx, std::vector<double>& fy,
                          const std::vector<std::uint8_t>& species,
                          const std::vector<std::pair<int, int>>& bridged_pairs, const Box& box,
                          const DiskSpecies& sp, const CapillaryBridge& bridge, double scale) {
  PairForceSums sums;
  const int n = static_cast<int>(x.size());
  fx.assign(n, 0.0);
  fy.assign(n, 0.0);
  std::vector<std::pair<int, int>> sorted = bridged_pairs;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double dx = box.min_image(x[j] - x[i]);
      const double dy = box.min_image(y[j] - y[i]);
      const PairConstants& pc = sp.pair(species[i], species[j]);
      bool bridged = std::binary_search(sorted.begin(), sorted.end(), std::make_pair(i, j));
      double r = 0.0;
      const double sigma = scale * pc.sigma;
      const double f = half_loop::PairEval<Law, BridgeLaw, kBridges, true>::eval(dx * dx + dy * dy, sigma, 1.0 / sigma,
                                                           pc.C_ij, bridged, bridge, sums, r);
      if (f == 0.0) continue;
      fx[i] -= f * dx / r;
      fy[i] -= f * dy / r;
      fx[j] += f * dx / r;
      fy[j] += f * dy / r;
    }
  }
  return sums;
}

}  // namespace

PairForceSums pair_forces(double exponent, const std::vector<double>& x,
                          const std::vector<double>& y, std::vector<double>& fx,
                          std::vector<double>& fy, NeighbourList& list, const Box& box,
                          const DiskSpecies& sp, const CapillaryBridge& bridge,
                          const PairForceOptions& opt) {
  PairForceSums sums;
  if (!with_repulsion_law(exponent, [&]<class Law>() {
        sums = half_pair_forces<Law, BridgeLaw>(x, y, fx, fy, list, box, sp, bridge, opt);
      })) {
    throw std::invalid_argument("repulsion exponent must be 0.5 or 1.5");
  }
  return sums;
}

PairForceSums brute_force_pair_forces(
    double exponent, const std::vector<double>& x, const std::vector<double>& y,
    std::vector<double>& fx, std::vector<double>& fy, const std::vector<std::uint8_t>& species,
    const std::vector<std::pair<int, int>>& bridged, const Box& box, const DiskSpecies& sp,
    const CapillaryBridge& bridge, bool bridges, double radius_scale) {
  const auto& b = bridged;
  const double s = radius_scale;
  PairForceSums sums;
  if (!with_repulsion_law(exponent, [&]<class Law>() {
        sums = bridges ? brute_force<Law, true>(x, y, fx, fy, species, b, box, sp, bridge, s)
                       : brute_force<Law, false>(x, y, fx, fy, species, b, box, sp, bridge, s);
      })) {
    throw std::invalid_argument("repulsion exponent must be 0.5 or 1.5");
  }
  return sums;
}

}  // namespace wetsim
