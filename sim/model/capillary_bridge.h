// The minimal capillary model, Eq. (1) of the paper, as a state machine per pair:
//   no bridge --(touch: r_ij <= R_i + R_j)--> bridge --(s > the law's rupture distance)--> none
// with s = r_ij - R_i - R_j the surface separation. While a bridge exists it pulls the pair
// together by its law (bridge_law.h; the paper's is the constant F_c = 1 whatever s, also while
// the disks overlap, so a bridge stretched from touch to rupture dissipates eps = F_c s_c). A
// ruptured bridge forms again only at the next touch. The transition is computed from the
// geometry of the step; the caller decides whether to commit it (once per step).
#pragma once

namespace wetsim {

inline constexpr double kCapillaryForce = 1.0;  // F_c: the unit of force

enum class BridgeTransition { kNone, kFormed, kHeld, kRuptured };

// The rupture test of the hysteresis, for every loop and lane type: a held bridge ends where
// its surface separation exceeds the law's rupture distance (a bool, or a lane mask).
template <class T>
auto stretched_past(T s, T rupture_distance) {
  return s > rupture_distance;
}

struct CapillaryBridge {
  double s_c = 0;  // eps / F_c: the paper's rupture distance, the scale every law is given

  // `touching` is r^2 <= sigma^2 (decided on squares so the list's fast path agrees exactly).
  template <class Law>
  BridgeTransition next(bool bridged, bool touching, double s) const {
    if (bridged) {
      return stretched_past(s, Law::rupture_distance(s_c)) ? BridgeTransition::kRuptured
                                                           : BridgeTransition::kHeld;
    }
    return touching ? BridgeTransition::kFormed : BridgeTransition::kNone;
  }
  static bool exists_after(BridgeTransition t) {
    return t == BridgeTransition::kFormed || t == BridgeTransition::kHeld;
  }
};

}  // namespace wetsim
