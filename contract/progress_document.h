// progress.json: where a running run is, refreshed by wetsim every few seconds and read by
// the driver's status line. Advisory: written without fsync, never read back by wetsim; a
// torn or stale one costs nothing (the reader waits for the next).
#pragma once

#include <cstdint>
#include <optional>

#include "contract/build_record.h"
#include "contract/document_fields.h"

namespace wetcontract {

struct ProgressDocument {
  using is_document = void;
  static constexpr const char* kDescription =
      "progress.json: where a running run is (advisory, refreshed every few seconds).";
  std::uint64_t step = 0, planned_steps = 0;
  int phase = 0;
  double forcing_time = 0;
  std::int64_t forcing_step = 0, forcing_steps = 0;
  double F_e = 0, particle_steps_per_second = 0, eta_seconds_at_most = -1, updated = 0;
  std::optional<BuildRecord> build;
  template <class V, class Self>
  static void fields(V& v, Self& s) {
    v("step", s.step, "Integration steps taken so far.");
    v("planned_steps", s.planned_steps, "Steps the whole run takes at most.");
    v("phase", s.phase, "The engine's phase: 0 inflating, 1 relaxing, 2 tempering (preparation), 3 forcing, "
      "4 done.");
    v("forcing_time", s.forcing_time, "Time since the forcing began (tau); 0 while preparing.");
    v("forcing_step", s.forcing_step, "Index of the forcing step under way.");
    v("forcing_steps", s.forcing_steps, "Number of forcing steps planned.");
    v("F_e", s.F_e, "The force now; 0 while preparing.");
    v("particle_steps_per_second", s.particle_steps_per_second,
      "Disks times steps per wall-clock second in this session.");
    v("eta_seconds_at_most", s.eta_seconds_at_most,
      "Seconds left if every planned step runs (an early stop ends sooner); -1 unknown.");
    v("updated", s.updated, "Unix time of this file.");
    v("build", s.build,
      "What runs this session: wetsim's build, its pair kernel and the host (null from "
      "builds before it was recorded).");
  }
};

}  // namespace wetcontract
