// What the engine hands to its files and takes from them, without knowing any file: the
// run's header, snapshot frames (and a snapshot to start from), and rows of output not yet
// written to run.h5. Rows live in the State between two flushes; a flush always precedes a
// checkpoint, so a checkpoint holds only the row counts already on disk (RowCounts), which
// resume uses to cut run.h5 back to them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace wetsim {

struct SeriesRow {           // one row every output.series_every tau during forcing
  double t = 0;              // time since the forcing started
  double F_e = 0;            // field amplitude
  double dvy = 0;            // Delta v_y (Eq. 6) from the column bins, over the last interval
  double dvy_harmonic = 0;   // (2/N) sum (v_y - <v_y>) cos(2 pi x / L), averaged over the
                             // interval (<v_y>: the mean, so a drift of the whole packing
                             // does not count)
  std::int64_t bridges = 0;  // live bridges now
  double rupture_rate_per_disk = 0;  // ruptures per disk per tau over the interval
  double v_com_x = 0, v_com_y = 0;   // centre-of-mass velocity now (mass-weighted)
  double kinetic = 0;                // kinetic energy now
  double potential = 0;              // repulsion + bridge potential energy now
  double injected = 0;               // work done by the field since the forcing started
  double dissipated = 0;             // eps x ruptures since the forcing started
  double drag_dissipated = 0;        // work done against drag since the forcing started
  double bridge_loss = 0;            // mechanical energy lost at bridge events (F_c s at rupture,
                                     // -F_c s at formation) since the forcing started: ~ eps each
  double energy_residual = 0;        // E_kin + E_pot + bridge_loss + drag - injected, minus its
                                     // value when the forcing started: the integration error
};

struct StepRow {           // one row per forcing step (ramp step, fixed run, quench)
  std::int32_t stage = 0;  // index of the stage in the schedule
  std::int32_t kind = 0;   // 0 fixed, 1 initial hold, 2 ramp step, 3 quench
  double F_e = 0;
  double t_start = 0;
  double t_end = 0;
  double dvy = 0;  // over the step's second half
  double dvy_harmonic = 0;
  double rupture_rate_per_disk = 0;  // over the second half (or the early stop's window)
  std::int32_t arrested = 0;         // a StepVerdict: 1 arrested, 0 fluid, -1 undetermined
  // Time-averaged column profiles over the second half, one value per bin.
  std::vector<double> v_y;
  std::vector<double> dvy_dx;
  std::vector<double> n_small;  // number density (per unit area) of small disks
  std::vector<double> n_large;
};

struct SnapshotFrame {  // particles ordered by id, so frames of one run line up
  std::int64_t step = 0;
  double time = 0;
  std::vector<double> position;       // 2N: x0 y0 x1 y1 ..., wrapped into [0, L)
  std::vector<double> velocity;       // 2N
  std::vector<std::int64_t> image;    // 2N: periodic image counters
  std::vector<std::int32_t> bridges;  // 2M: pairs of ids (lower id first), sorted
};

struct OutputBuffer {
  std::vector<SeriesRow> series;
  std::vector<StepRow> steps;
  std::vector<SnapshotFrame> snapshots;
  bool empty() const { return series.empty() && steps.empty() && snapshots.empty(); }
  void clear() {
    series.clear();
    steps.clear();
    snapshots.clear();
  }
};

struct RunFileHeader {  // written once at creation; time independent
  double L = 0;
  std::vector<double> radius;         // by id
  std::vector<std::int32_t> species;  // by id: 0 small, 1 large
  std::vector<double> bin_centres;    // x of each column bin
  std::string spec_json;              // canonical spec, stored as an attribute
  double dt = 0;                      // the time step the run takes (tau); 0: not a run's file
};

// For starting a run from another run's snapshot (preparation protocol "snapshot").
struct StoredSnapshot {
  RunFileHeader header;  // L, radius, species (spec_json and bin_centres as stored)
  SnapshotFrame frame;
};

struct RowCounts {  // rows already in run.h5
  std::uint64_t series = 0;
  std::uint64_t steps = 0;
  std::uint64_t snapshots = 0;
};

}  // namespace wetsim
