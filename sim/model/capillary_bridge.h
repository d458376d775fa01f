// The minimal capillary model, Eq. (1) of the paper, as a state machine per pair:
//   no bridge --(touch: r_ij <= R_i + R_j)--> bridge --(the law's rupture: s > s_c)--> no bridge
// with s = r_ij - R_i - R_j the surface separation. While a bridge exists it pulls the pair
// together by its law (bridge_law.h; the paper's is the constant F_c = 1 whatever s, also while
// the disks overlap, so a bridge stretched from touch to rupture dissipates eps = F_c s_c). A
// ruptured bridge forms again only at the next touch. The transition is computed from the
// geometry of the step; the caller decides whether to commit it (once per step).
#pragma once

namespace wetsim {

inline constexpr double kCapillaryForce = 1.0;  // F_c: the unit of force

enum class BridgeTransition { kNone, kFormed, kHeld, kRuptured };

struct CapillaryBridge {
  double s_c = 0;  // rupture distance = eps / F_c

  // `touching` is r^2 <= sigma^2 (decided on squares so the list's fast path agrees exactly).
  template <class Law>
  BridgeTransition next(bool bridged, bool touching, double s) const {
    if (bridged) return Law::ruptures(s, s_c) ? BridgeTransition::kRuptured : BridgeTransition::kHeld;
    return touching ? BridgeTransition::kFormed : BridgeTransition::kNone;
  }
  static bool exists_after(BridgeTransition t) {
    return t == BridgeTransition::kFormed || t == BridgeTransition::kHeld;
  }
};

}  // namespace wetsim
