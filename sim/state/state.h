// Everything a checkpoint must restore, in one place (STYLE: nothing checkpointable lives in
// statics or law objects). What is not here is derived: the species constants, the box, the
// forcing plan (from the spec) and the neighbour list's layout (rebuilt from ref_x/ref_y).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "neighbours/neighbour_list.h"
#include "state/output_rows.h"
#include "state/rng.h"

namespace wetsim {

enum class Phase : std::uint8_t { kInflate = 0, kRelax = 1, kTemper = 2, kForcing = 3, kDone = 4 };

// The phases' names, written once: as `inspect` shows a checkpoint's phase, and as a progress
// line says what the run is doing.
struct PhaseNames {
  const char* name;
  const char* doing;
};
inline PhaseNames phase_names(Phase p) {
  switch (p) {
    case Phase::kInflate:
      return {"inflate", "preparing: inflating"};
    case Phase::kRelax:
      return {"relax", "preparing: relaxing"};
    case Phase::kTemper:
      return {"temper", "preparing: tempering"};
    case Phase::kForcing:
      return {"forcing", "forcing"};
    case Phase::kDone:
      return {"done", "done"};
  }
  return {"?", "?"};
}

// Column-bin sums over a window of samples (docs/architecture.md, "Observables").
struct BinSums {
  std::vector<double> vy_sum;       // sum over samples of sum over disks in the bin of v_y
  std::vector<double> small_count;  // sum over samples of the number of small disks in the bin
  std::vector<double> large_count;
  double harmonic_sum = 0;  // sum over samples of (2/N) sum_i v_y,i cos(2 pi x_i / L)
  std::uint64_t samples = 0;
  void reset(std::size_t bins) {
    vy_sum.assign(bins, 0.0);
    small_count.assign(bins, 0.0);
    large_count.assign(bins, 0.0);
    harmonic_sum = 0;
    samples = 0;
  }
};

// The early stop's sliding window over the last `arrested_time` of a fixed step, one block
// per sample of the column bins: the ruptures in the block and the sample's Delta v_y (NaN
// when a bin at x = 0 or L/2 was empty). Rings indexed by filled % size.
struct QuietWindow {
  std::vector<std::uint64_t> ruptures;
  std::vector<double> dvy;
  std::uint64_t filled = 0;           // blocks completed since the forcing step began
  std::uint64_t open_ruptures = 0;    // ruptures since the last sample (the block being filled)
  std::uint64_t window_ruptures = 0;  // sum of `ruptures` (exact: integers)
  void reset(std::size_t blocks) {
    ruptures.assign(blocks, 0);
    dvy.assign(blocks, 0.0);
    filled = open_ruptures = window_ruptures = 0;
  }
};

// Verdict of a forcing step. Undetermined: a column bin at x = 0 or L/2 stayed empty, so
// Delta v_y is not defined; never read as fluid (or arrested).
enum class StepVerdict : std::int32_t { kFluid = 0, kArrested = 1, kUndetermined = -1 };
inline const char* verdict_name(std::int32_t v) {
  return v == 1 ? "arrested" : v == 0 ? "fluid" : "undetermined";
}

// Summary of a finished forcing step, kept for result.json.
struct StepSummary {
  std::int32_t stage = 0, kind = 0;
  double F_e = 0, t_start = 0, t_end = 0, dvy = 0, dvy_harmonic = 0;
  double rupture_rate = 0;    // ruptures per disk per tau over the verdict's window
  std::int32_t arrested = 0;  // a StepVerdict
  double arrest_time = -1;    // early stop: start of the quiet window (time since the step began)
};

struct State {
  // Disks, in memory order; id is the stable identity (snapshots and bridges use it).
  std::vector<std::int32_t> id;
  std::vector<std::uint8_t> species;
  std::vector<double> x, y, vx, vy;  // positions (wrapped at each list rebuild), velocities
  std::vector<double> fx, fy;        // pair + field force at the current positions
  std::vector<double> field_fy;      // the field's part of fy (for the injected work)
  // Periodic image counters. 64-bit: an arrested packing drifts along y as a whole, ever
  // faster (net field force F_e sum cos ~ F_e sqrt(N) / 2), and over a month-long run a
  // 32-bit counter could overflow (undefined behaviour). Checkpoint format 3.
  std::vector<std::int64_t> image_x, image_y;
  // Gear: scaled derivatives r_k = dt^k / k! d^k r / dt^k, k = 1..5 (empty for Verlet).
  std::array<std::vector<double>, 5> gear_x, gear_y;

  // Neighbour list: the positions it was built from, and the list with its bridge flags.
  std::vector<double> ref_x, ref_y;
  NeighbourList pairs;

  // The time step the run was started with. dt = 0 in a spec means "derive it", and another
  // build of wetsim may derive another one; Gear's scaled derivatives and every step count
  // depend on it, so a resumed run must go on with exactly this one.
  double dt = 0;

  // Protocol progress.
  Phase phase = Phase::kInflate;
  std::uint64_t step = 0;                // steps since the run began
  std::uint64_t phase_step = 0;          // steps into the current phase
  std::uint64_t forcing_start = 0;       // step at which the forcing began
  std::uint32_t forcing_index = 0;       // index into the forcing plan
  std::uint64_t forcing_step = 0;        // steps into the current forcing step
  std::uint64_t forcing_steps_done = 0;  // (plan steps may be skipped: stop_at_transition)
  Rng rng;

  // Observable accumulators.
  BinSums interval;            // since the last series row
  BinSums half;                // over the current forcing step's second half
  std::uint64_t ruptures = 0;  // since the forcing began
  std::uint64_t ruptures_interval = 0, ruptures_half = 0;
  double injected = 0;          // work of the field since the forcing began
  double drag_work = 0;         // work against drag since the forcing began
  double bridge_loss = 0;       // energy lost at bridge events since the forcing began
  double energy_reference = 0;  // E_kin + E_pot when the forcing began
  QuietWindow quiet;            // early stop: ruptures and Delta v_y over the last arrested_time
  std::vector<StepSummary> finished_steps;
  double max_overlap_seen = 0;  // largest overlap / (R_i + R_j) during the forcing

  // Output: rows not yet in run.h5 (always empty at a checkpoint) and rows already there.
  OutputBuffer pending;
  RowCounts written;

  // Performance bookkeeping (not physics; excluded from bitwise comparisons).
  double wall_seconds = 0;

  std::size_t size() const { return x.size(); }
};

}  // namespace wetsim
