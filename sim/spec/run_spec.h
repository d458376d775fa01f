// The run specification: every parameter of one run, as typed values with their defaults.
// This is what `wetsim run SPEC.json` reads (docs/architecture.md, "The worker contract"). Parsing
// and validation live in spec_json.cpp so that no physics header sees JSON.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "spec/variants.h"

namespace wetsim {

// Bump when the meaning of a field changes: it is part of the canonical spec and so of the hash.
// 2: the arrest test per disk (forcing.arrest_rupture_rate_per_disk), the early stop over a
// sliding window, the harmonic relative to the mean v_y.
inline constexpr int kSpecVersion = 3;

struct ModelParams {
  double phi = 0.70;      // target area fraction
  double epsilon = 0.01;  // rupture energy eps = F_c s_c (Eq. 1); s_c = eps since F_c = 1
  double L = 18.0;        // box side = forcing wavelength lambda
  double exponent =
      0.5;           // repulsion exponent a of Eq. (2a): 0.5 or 1.5 (see model/repulsion_law.h)
  double C = 100.0;  // hardness C of Eq. (2b)
  double radius_ratio = 1.4;  // R_l / R_s, with R_s + R_l = 1
  bool capillary = true;      // false: repulsion-only scene (no bridges at all)
  bool operator==(const ModelParams&) const = default;
};

struct NumericsParams {
  std::string integrator = "verlet";  // "verlet" or "gear5"
  double dt = 0.0;                    // 0: derived from the stiffest contact (see time_step.h)
  double skin = 0.3;                  // Verlet-list skin beyond R_i + R_j + s_c
  bool check_neighbours = false;      // compare the list against O(N^2) every step (slow)
  // OpenMP threads for one large run: the pair loop's rows and the per-disk loops are split
  // into this many parts. The pair forces of each part are summed in part order, so the bits
  // depend on it (deterministically): it is part of the spec and of the run id when != 1.
  int threads = 1;
  // When a bridge forms or ruptures inside a step: "exact" finds the instant and corrects the
  // pair for the part of the step its force should (not) have acted, so a rupture dissipates
  // eps exactly (integrate/exact_bridge_events.h; verlet only); "step" books it at the end of
  // the step, first order in dt (what gear5 does). "" = the integrator's own, see
  // bridge_event_timing().
  std::string bridge_events;
  // Which pair loop: "half" (pair_forces.h: each pair once, its force scattered onto both
  // disks) or "full" (full_pair_kernel.h: each pair in both rows, rows summed in SIMD lanes).
  // Same forces to rounding; the bits differ, so it is part of the spec.
  std::string pair_kernel = "half";
  bool operator==(const NumericsParams&) const = default;
};

// The integrator's own timing (spec/variants.h) where the spec names none.
inline std::string bridge_event_timing(const NumericsParams& n) {
  if (!n.bridge_events.empty()) return n.bridge_events;
  const IntegratorVariant* v = find_integrator(n.integrator);
  return std::string(v ? v->default_bridge_events : "step");
}

// Guards that stop a run that went numerically wrong (exit 3) instead of producing garbage.
struct GuardParams {
  // Largest allowed overlap, in units of R_i + R_j. a = 3/2 contacts (C = 100) reach 0.25 in
  // the fluidized state's fastest collisions (relative speed ~2); half the contact distance
  // is beyond any sound state of either law.
  double max_overlap = 0.5;
  double max_kinetic_per_disk = 10;  // per disk, relative to the centre of mass: blown up beyond
  // |energy balance residual| / (energy that went through the system + N eps). With exact
  // bridge events a few 1e-4 at dt = 1e-3, phi = 0.7; booked at the step's end (bridge_events
  // "step") first order in dt, about 1 % there; garbage is >> 10 %.
  double max_energy_error = 0.1;
  bool operator==(const GuardParams&) const = default;
};

struct PreparationParams {
  std::string protocol = "I";  // "I", "II" or "snapshot"
  std::uint64_t seed = 1;
  double drag = 1.0;                 // b of Eq. (5) during inflation, relaxation and tempering
  double initial_scale = 0.2;        // radii start at this fraction of their final value
  double inflation_time = 100;       // tau to grow the radii to their final value
  double relax_max_overlap = 1e-3;   // relaxation ends once the largest overlap / (R_i+R_j) <
  double relax_max_kinetic = 1e-8;   // ... and the kinetic energy per disk < this
  double relax_max_time = 2000;      // give up (error) after this long
  double temper_time = 200;          // protocol II: tempering with bridges and drag on
  std::string snapshot_file;         // protocol "snapshot": an H5MD run.h5 of another run
  std::int64_t snapshot_frame = -1;  // frame index; -1 = the last one
  // protocol "snapshot": Gaussian velocities of this standard deviation (per component, net
  // momentum removed) added to the stored ones, drawn from `seed`, so that branches started
  // from one snapshot with different seeds part ways. 0 = the stored velocities exactly.
  double velocity_noise = 0.0;
  bool operator==(const PreparationParams&) const = default;
};

// One stage of the forcing schedule. A list of stages runs in order.
struct ForcingStage {
  std::string schedule = "ramp";  // "fixed", "ramp" or "quench"
  // fixed
  double F_e = 0.0;
  double duration = 0.0;
  bool early_stop = false;  // stop once arrested over the last `arrested_time`
  // Early stop: over the last arrested_time tau the ruptures per disk per tau are below
  // forcing.arrest_rupture_rate_per_disk and |<Delta v_y>| is below forcing.arrest_dvy.
  double arrested_time = 200.0;
  // ramp (down when stop < start, up when stop > start)
  double start = 0.02;
  double stop = 0.004;
  double step = 0.0005;
  double hold = 300.0;
  double initial_hold = 1000.0;
  bool stop_at_transition = false;  // end the ramp at the first step that changes state
  // quench: drag on for `duration` at force F_e (usually 0)
  double drag = 1.0;
  bool operator==(const ForcingStage&) const = default;
};

struct ForcingParams {
  std::vector<ForcingStage> stages{ForcingStage{}};  // never empty: default one ramp
  // Arrested: fewer ruptures per disk per tau than this (intensive, so that one threshold
  // means the same at every L; 1/280 is one rupture per tau in the N = 280 packing of
  // phi = 0.7, L = 18, the old whole-system threshold) ...
  double arrest_rupture_rate_per_disk = 1.0 / 280.0;
  double arrest_dvy = 0.01;  // ... and |<Delta v_y>| below this, over a step's 2nd half
  bool operator==(const ForcingParams&) const = default;
};

struct OutputParams {
  double series_every = 1.0;    // tau between time-series rows
  double bin_width = 1.0;       // column-bin width (rounded so that an even number fits L)
  double sample_every = 0.05;   // tau between samples of the bins
  double snapshot_every = 0.0;  // tau between extra snapshots; 0 = only at step ends
  bool operator==(const OutputParams&) const = default;
};

struct CheckpointParams {
  double every_seconds = 600;  // wall-clock seconds between checkpoints
  bool operator==(const CheckpointParams&) const = default;
};

struct RunSpec {
  ModelParams model;
  NumericsParams numerics;
  GuardParams guards;
  PreparationParams preparation;
  ForcingParams forcing;
  OutputParams output;
  CheckpointParams checkpoint;
  bool operator==(const RunSpec&) const = default;
};

}  // namespace wetsim
