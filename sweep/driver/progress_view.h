// What the driver shows while it works: in a terminal one status line redrawn every second
// (the study-wide share done and its ETA at this session's pace, counts per state, and for
// each running run its simulated time, speed and ETA from the worker's progress.json);
// otherwise plain log lines, with a summary every 30 seconds.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "run_store.h"

namespace wetsweep {

struct RunProgress {  // a worker's progress.json
  double forcing_time = 0;
  double particle_steps_per_second = 0;
  double eta_seconds_at_most = -1;
  double fraction = 0;  // step / planned steps
  double age_seconds = 0;
  std::int64_t step = 0;  // at the latest update (always written at a checkpoint)
  bool forcing = false;   // past the preparation
  double F_e = 0;
  std::int64_t forcing_step = 0, forcing_steps = 0;
};
// "preparing" or "F_e = 0.0085, forcing step 8/16, t = 340 tau".
std::string progress_label(const RunProgress& p);
std::optional<RunProgress> read_progress(const std::filesystem::path& dir);
std::string format_duration(double seconds);

// The share of a study's registered work that is done: the cost (N x planned steps) of its
// finished and failed runs, and of each running run the part its progress reports, over the
// cost of them all; by run counts where no run has a cost. Weighed by cost, one L = 120 run
// half done moves the share as much as the 20 L = 18 runs it equals, and the ETA from its pace
// agrees with status's (a count of runs made the two differ tenfold on the large-L study).
struct RunningShare {
  double cost = 0, fraction = 0;
};
double work_share(const std::map<wetstore::RunState, double>& cost_by_state,
                  const std::map<wetstore::RunState, int>& count_by_state,
                  const std::vector<RunningShare>& running);

class ProgressView {
 public:
  // Counts are those of the driver's studies (a store may hold others).
  ProgressView(bool live, std::ostream& out, std::vector<std::int64_t> studies)
      : live_(live), out_(out), studies_(std::move(studies)) {}
  void log(const std::string& line);
  void update(const wetstore::Store& store,
              const std::map<std::string, wetstore::RunRecord>& running,
              const std::filesystem::path& root);
  void done();

 private:
  std::string summary(const wetstore::Store& store,
                      const std::map<std::string, wetstore::RunRecord>& running,
                      const std::filesystem::path& root) const;
  bool live_;
  std::ostream& out_;
  std::vector<std::int64_t> studies_;
  std::string line_;  // the status line now on screen (live mode)
  // The study-wide share when the view first looked, and when: the ETA's pace.
  mutable double first_share_ = -1;
  mutable std::chrono::steady_clock::time_point first_at_{};
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace wetsweep
