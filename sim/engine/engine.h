// One run's physics, start to finish, without any file: preparation (protocols I, II or a
// stored snapshot), the forcing plan, observables and guards. Output rows accumulate in
// State::pending for the caller (run_folder.cpp) to write; the caller decides when to pause
// for a checkpoint. Separating the two keeps the engine testable in memory and bit-exact:
// pausing, saving and restoring never touch the arithmetic.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/column_bins.h"
#include "engine/forcing_plan.h"
#include "forces/force_field.h"
#include "integrate/integrator.h"
#include "spec/run_spec.h"
#include "state/output_rows.h"
#include "state/state.h"

namespace wetsim {

// The run went numerically wrong (or preparation cannot succeed): exit 3, never a result.
class InstabilityError : public std::runtime_error {
 public:
  InstabilityError(std::uint64_t step, double t, const std::string& cause, double suggested_dt);
  std::uint64_t step;
  std::string cause;
  double suggested_dt;
};

class Engine {
 public:
  explicit Engine(const RunSpec& spec);

  void initialise();  // fresh run from the spec's protocol (I, II, or snapshot: call below)
  void initialise_from_snapshot(const StoredSnapshot& snap);
  void restore(State s, const std::vector<IdPair>& bridges);  // from a checkpoint
  // A protocol-I or II run from the prepared packing of another run of the same preparation
  // (prepared_state.h): restores it and enters the forcing, bit for bit where preparing
  // afresh would have entered it.
  void start_from_prepared(State s, const std::vector<IdPair>& bridges);
  // Called with the state at the end of the preparation, just before the forcing begins (the
  // state start_from_prepared takes).
  void set_on_prepared(std::function<void(State&)> f) { on_prepared_ = std::move(f); }

  enum class Stop { kDone, kPaused };
  // Steps until the run is done or should_pause() (asked before every step) says so.
  Stop advance(const std::function<bool()>& should_pause);

  State& state() { return s_; }
  const State& state() const { return s_; }
  const RunSpec& spec() const { return spec_; }
  double dt() const { return dt_; }
  double phi_actual() const;
  const ColumnBins& bins() const { return bins_; }
  const ForceField& forces() const { return ff_; }
  ForceField& forces() { return ff_; }  // for tools (bench: the full kernel's lanes)
  const std::vector<ForcingStep>& plan() const { return plan_; }
  RunFileHeader header(const std::string& spec_json) const;
  SnapshotFrame snapshot() const;
  Environment environment() const;  // of the step about to be taken

  // Called with the state of the plan's last step, when that step is a fixed force that ran
  // its whole duration, just before its verdict: run_folder.cpp saves it as continuation.bin.
  void set_before_last_verdict(std::function<void(State&)> f) {
    before_last_verdict_ = std::move(f);
  }
  // After restore() from another run's continuation state whose spec differed only in a
  // longer final fixed step (at least twice as long): makes the state exactly the longer
  // run's at that step (its verdict window, the step's second half, has not begun).
  void continue_longer();

  static int disk_count(const ModelParams& m);
  // Steps the run takes at most: inflation, tempering and the whole forcing plan (the
  // relaxation, early stops and stop_at_transition are not known in advance). For costs
  // and ETAs.
  std::uint64_t planned_steps() const;

 private:
  void add_velocity_noise(double sigma);  // preparation.velocity_noise of a snapshot start
  void place_disks();
  void enter_forcing();
  void begin_forcing_step();
  void after_step(const PairForceSums& sums);
  void forcing_bookkeeping(const PairForceSums& sums);
  void finish_forcing_step(bool early);
  void emit_series_row();
  void check_guards(const PairForceSums& sums);
  // Stops the run (InstabilityError: exit 3). When a smaller dt cannot help (a jammed
  // preparation), no dt is suggested.
  [[noreturn]] void fail(const std::string& cause, bool smaller_dt_helps = true) const;
  bool in_second_half() const;
  // The early stop's sliding window (State::quiet).
  std::size_t quiet_blocks(const ForcingStep& fs) const;
  double quiet_window_tau() const;
  double quiet_window_dvy() const;
  bool quiet_window_arrested() const;
  void push_quiet_block(double dvy);
  double per_disk_rate(std::uint64_t ruptures, double tau) const;

  RunSpec spec_;
  double dt_;
  ModelConstants constants_;  // derived from spec_.model once; ff_ holds its species and bridge
  ForceField ff_;
  std::unique_ptr<Integrator> integrator_;
  std::vector<ForcingStep> plan_;
  ColumnBins bins_;
  std::uint64_t inflate_steps_, relax_check_steps_, relax_max_steps_, temper_steps_;
  std::uint64_t sample_steps_, series_steps_, snapshot_steps_, sort_steps_;
  State s_;
  std::function<void(State&)> before_last_verdict_;
  std::function<void(State&)> on_prepared_;
  void prepared();  // the preparation ends: on_prepared_, then the forcing
};

}  // namespace wetsim
