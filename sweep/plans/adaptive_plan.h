// Measurements whose runs depend on earlier results: the F_s bisection (bisection_plan.h)
// plans trial forces from the trials already done; the fluidization branches
// (branch_plan.h) start from their parents' solidified snapshots once those exist. A plan
// keeps no state of its own: everything it decided is in the store, so a resumed driver
// (or one that was killed mid-decision) continues exactly where the store says.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "run_store.h"
#include "study/study.h"

namespace wetsweep {

class AdaptivePlan {
 public:
  virtual ~AdaptivePlan() = default;
  // Registers (and links to the study) the runs that the results so far call for, and
  // re-links those planned before (a relaunch unlinks every run first). Idempotent.
  virtual void advance() = 0;
  // What the plan decided since the last call, one "wetsweep: ..." line each, for the
  // driver's log ("" when nothing changed).
  std::string news() {
    std::string out;
    std::swap(out, news_);
    return out;
  }

 protected:
  void say(const std::string& what) {
    news_ += (news_.empty() ? "wetsweep: " : "\nwetsweep: ") + what;
  }

 private:
  std::string news_;
};

struct PlanContext {
  wetstore::Store& store;
  std::int64_t study_id;
  Study study;
  std::string wetsim;
  int jobs;  // workers of this driver (the bisection's default width)
};

// nullptr for the measurements whose runs are all known up front.
std::unique_ptr<AdaptivePlan> make_adaptive_plan(const PlanContext& ctx);

}  // namespace wetsweep
