// `--notify CMD` (or a study's "notify" key): the user's command, run when a study finishes,
// when one of its runs fails, and when nothing has ended for --notify-stall minutes while runs
// are running. It runs through /bin/sh with the event in its environment (WETSWEEP_EVENT
// finished | run_failed | stalled, WETSWEEP_STUDY, WETSWEEP_STORE, WETSWEEP_RUN for a failed
// run, WETSWEEP_MESSAGE, and the study's counts WETSWEEP_DONE, WETSWEEP_FAILED,
// WETSWEEP_RUNNING, WETSWEEP_WAITING), with a time limit of 60 s. Its failure is logged and
// never stops the driver.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "driver/driver_options.h"
#include "driver/progress_view.h"
#include "run_store.h"

namespace wetsweep {

class Notifier {
 public:
  Notifier(const wetstore::Store& store, const DriverOptions& opt,
           const std::vector<std::int64_t>& studies);
  // After workers ended: a run newly failed, a study with nothing left.
  void after_ends(ProgressView& view);
  // Every turn of the session: nothing ended for too long while `running` runs run.
  void idle(std::size_t running, ProgressView& view);

 private:
  struct Watched {
    std::string name, command;
    std::set<std::string> failed;  // known failed runs
    bool had_work = false, finished = false;
  };
  void send(const Watched& w, std::int64_t id, const std::string& event, const std::string& run,
            const std::string& message, ProgressView& view) const;
  const wetstore::Store& store_;
  std::map<std::int64_t, Watched> studies_;
  double stall_seconds_;
  std::chrono::steady_clock::time_point last_end_ = std::chrono::steady_clock::now();
  bool stall_told_ = false;
};

}  // namespace wetsweep
