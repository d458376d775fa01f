// Default time step from the stiffest contact (docs/architecture.md, "Numerics"). The hardest
// contact a run holds for long is a pair pressed together by one bridge: overlap delta0 = (F_c /
// C_ij)^(1/a), stiffness k = a C_ij delta0^(a-1), period T = 2 pi sqrt(mu / k) with the reduced
// mass mu. For a = 1/2 the stiffness grows without bound as delta -> 0, but the force there is
// tiny; the loaded contact is what limits the error: dt <= T / n_T over the pairs. The rupture
// distance bounds it too: dt <= s_c / (n_a v_ref), v_ref = 1 (the fastest relative speeds of the
// fluidized state). n_T and n_a come from the ladders (`wetsim bench accuracy`,
// tests/data/accuracy_ladder.csv, and the F_s ladder, tests/data/fs_dt_ladder.csv; their verdicts in
// ladder_verdict.h, which tests/test_ladder_verdict.cpp checks this rule against):
//   - bridge events booked at the end of the step (numerics.bridge_events "step": gear5, and
//     repulsion-only scenes): each event costs about F_c v dt / 2, so the energy balance is
//     first order in dt and sets the step: n_T = 100, n_a = 10 for a = 1/2 (1.0e-3 at eps =
//     0.01, balance 0.93 %) and 40 for a = 3/2 (2.5e-4, balance 0.55 %);
//   - exact bridge events (verlet's default): in the fluidized scene the balance is within 1 %
//     up to 5e-3 at a = 1/2 (0.30 %) and 1e-2 at a = 3/2 (0.02 %); at a = 1/2, F_s by bisection
//     agrees with the smallest rung's within its seed error up to 2.5e-3 at L = 18 and 40, but
//     the trials' own balance, arrested packings included, holds 1 % only up to 1e-3 (0.16 %;
//     2.1 % at 2.5e-3, and at 5e-3 every arresting trial tripped the energy guard: the contacts
//     of an arrested packing at a = 1/2, stiffest where they barely touch, are the hard case):
//     so a = 1/2 keeps the counts of step events (1.0e-3 at eps = 0.01); a = 3/2 takes n_T = 70
//     and n_a = 1 (1.0e-2: a bridge must not form and rupture within one step at v_ref).
// The result is rounded down to two significant digits.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/capillary_bridge.h"
#include "model/disk_species.h"
#include "model/model_constants.h"
#include "spec/run_spec.h"

namespace wetsim {

inline constexpr double kReferenceSpeed = 1.0;

// n_T: steps per loaded-contact period; n_a: steps to cross s_c at v_ref (the ladders, above).
struct StepCounts {
  double per_period, per_rupture;
};
inline StepCounts step_counts(double exponent, bool exact_events) {
  if (exact_events && exponent == 1.5) return {70.0, 1.0};
  return {100.0, exponent == 1.5 ? 40.0 : 10.0};
}

inline double loaded_contact_period(const DiskSpecies& sp, double exponent, int si, int sj) {
  const PairConstants& pc = sp.pair(si, sj);
  const double mu = sp.mass(si) * sp.mass(sj) / (sp.mass(si) + sp.mass(sj));
  const double delta0 = std::pow(kCapillaryForce / pc.C_ij, 1.0 / exponent);
  const double k = exponent * pc.C_ij * std::pow(delta0, exponent - 1.0);
  return 2.0 * std::numbers::pi * std::sqrt(mu / k);
}

inline double default_time_step(const DiskSpecies& sp, double exponent, double s_c,
                                bool exact_events) {
  double t = loaded_contact_period(sp, exponent, 0, 0);
  t = std::min(t, loaded_contact_period(sp, exponent, 0, 1));
  t = std::min(t, loaded_contact_period(sp, exponent, 1, 1));
  const StepCounts n = step_counts(exponent, exact_events);
  const double raw = std::min(t / n.per_period, s_c / (n.per_rupture * kReferenceSpeed));
  const double scale = std::pow(10.0, std::floor(std::log10(raw)) - 1.0);
  return std::floor(raw / scale) * scale;
}

// The dt a run uses: the spec's, or the default above for its model.
inline double spec_time_step(const RunSpec& spec) {
  if (spec.numerics.dt > 0) return spec.numerics.dt;
  const ModelConstants k(spec.model, spec.numerics.skin);
  // Repulsion-only scenes have no rupture distance to resolve, and no events to place.
  const double s_c = spec.model.capillary ? k.rupture_distance : 1.0;
  const bool exact = spec.model.capillary && bridge_event_timing(spec.numerics) == "exact";
  return default_time_step(k.species, spec.model.exponent, s_c, exact);
}

// The smallest skin that keeps every live bridge in the list: a bridged pair at gap s_c opens
// by its relative speed times dt before the pair loop sees it rupture, and must still be in
// the list then (else: "live bridge fell out"). Relative speeds of the sheared packings stay
// below kMaxRelativeSpeed = 3 (the fastest head-on collisions of the hard-case tests), so the
// skin must exceed 3 dt: 0.03 at the largest default dt = 1e-2, far below the 0.3 in use.
inline constexpr double kMaxRelativeSpeed = 3.0;
inline double minimum_skin(const RunSpec& spec) { return kMaxRelativeSpeed * spec_time_step(spec); }

}  // namespace wetsim
