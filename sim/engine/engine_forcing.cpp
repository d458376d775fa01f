// Engine, part three: the forcing steps. Samples the column bins, writes series rows,
// classifies each step (arrested or fluid over its second half, or by the early-stop test),
// and moves through the plan (stop_at_transition included).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/engine.h"

namespace wetsim {
namespace {

// Whether t_steps into the forcing is a periodic snapshot's step (snapshot_every > 0).
bool periodic_snapshot_at(std::uint64_t t_steps, std::uint64_t every) {
  return every > 0 && t_steps % every == 0;
}

}  // namespace

void Engine::enter_forcing() {
  s_.phase = Phase::kForcing;
  s_.phase_step = 0;
  s_.forcing_start = s_.step;
  s_.forcing_index = 0;
  s_.ruptures = 0;
  s_.injected = 0;
  s_.drag_work = 0;
  s_.bridge_loss = 0;
  // measure() sees the bridges that the first forcing step will form (protocol I switches
  // them on now) and counts their potential; the step then books their formation in
  // bridge_loss. The reference is the energy before they form: add back what measure()
  // booked as bridge events. (Found by a jammed packing, where every contact forms a bridge
  // at an overlap and the balance was off by the sum of those overlaps.)
  const PairForceSums m = ff_.measure(s_, environment());
  s_.energy_reference = kinetic_energy(s_, ff_.inv_mass()) + m.potential + m.bridge_loss;
  s_.interval.reset(bins_.count());
  s_.ruptures_interval = 0;
  s_.pending.snapshots.push_back(snapshot());
  begin_forcing_step();
}

void Engine::begin_forcing_step() {
  s_.forcing_step = 0;
  s_.half.reset(bins_.count());
  s_.ruptures_half = 0;
  const ForcingStep& fs = plan_[s_.forcing_index];
  s_.quiet.reset(fs.early_stop ? quiet_blocks(fs) : 0);
}

std::size_t Engine::quiet_blocks(const ForcingStep& fs) const {
  return static_cast<std::size_t>(
      std::max<std::uint64_t>(1, (fs.arrested_steps + sample_steps_ - 1) / sample_steps_));
}

double Engine::quiet_window_tau() const {
  return static_cast<double>(s_.quiet.ruptures.size() * sample_steps_) * dt_;
}

double Engine::per_disk_rate(std::uint64_t ruptures, double tau) const {
  return static_cast<double>(ruptures) / (static_cast<double>(s_.size()) * tau);
}

// Mean Delta v_y over the window, oldest block first (a fixed order: the same bits on resume).
double Engine::quiet_window_dvy() const {
  const std::size_t w = s_.quiet.dvy.size();
  double sum = 0;
  for (std::size_t k = 0; k < w; ++k) sum += s_.quiet.dvy[(s_.quiet.filled + k) % w];
  return sum / static_cast<double>(w);
}

// Arrested over the whole window: its rupture rate per disk below the threshold (not zero:
// a large packing that has just arrested still breaks a bridge now and then) and its mean
// Delta v_y below arrest_dvy (NaN, from an empty bin, never passes).
bool Engine::quiet_window_arrested() const {
  const QuietWindow& q = s_.quiet;
  if (q.ruptures.empty() || q.filled < q.ruptures.size()) return false;
  if (!(per_disk_rate(q.window_ruptures, quiet_window_tau()) <
        spec_.forcing.arrest_rupture_rate_per_disk))
    return false;
  return std::fabs(quiet_window_dvy()) < spec_.forcing.arrest_dvy;
}

void Engine::push_quiet_block(double dvy) {
  QuietWindow& q = s_.quiet;
  const std::size_t w = q.ruptures.size();
  if (w == 0) return;
  const std::size_t k = q.filled % w;
  if (q.filled >= w) q.window_ruptures -= q.ruptures[k];
  q.ruptures[k] = q.open_ruptures;
  q.dvy[k] = dvy;
  q.window_ruptures += q.open_ruptures;
  q.open_ruptures = 0;
  ++q.filled;
}

bool Engine::in_second_half() const { return s_.forcing_step > plan_[s_.forcing_index].steps / 2; }

void Engine::forcing_bookkeeping(const PairForceSums& sums) {
  const ForcingStep& fs = plan_[s_.forcing_index];
  ++s_.forcing_step;
  const bool second_half = in_second_half();
  s_.ruptures += sums.ruptures;
  s_.bridge_loss += sums.bridge_loss;
  s_.ruptures_interval += sums.ruptures;
  if (second_half) s_.ruptures_half += sums.ruptures;
  s_.quiet.open_ruptures += sums.ruptures;
  const std::uint64_t t_steps = s_.step - s_.forcing_start;
  bool quiet = false;
  if (t_steps % sample_steps_ == 0) {
    push_quiet_block(bins_.sample(s_, s_.interval, second_half ? &s_.half : nullptr));
    quiet = fs.early_stop && quiet_window_arrested();
  }
  if (t_steps % series_steps_ == 0) emit_series_row();
  if (periodic_snapshot_at(t_steps, snapshot_steps_)) s_.pending.snapshots.push_back(snapshot());
  if (s_.forcing_step >= fs.steps || quiet) {
    // The last fixed step ran its whole duration: keep its state as it is before the verdict,
    // from which a longer trial (twice the duration or more) can go on bit for bit.
    if (!quiet && before_last_verdict_ && fs.kind == StepKind::kFixed &&
        s_.forcing_index + 1 == plan_.size())
      before_last_verdict_(s_);
    finish_forcing_step(quiet);
  }
}

void Engine::continue_longer() {
  const ForcingStep& fs = plan_.back();
  if (s_.phase != Phase::kForcing || s_.forcing_index + 1 != plan_.size() ||
      fs.kind != StepKind::kFixed)
    throw std::invalid_argument("the state is not at the end of a final fixed-force step");
  if (2 * s_.forcing_step > fs.steps)
    throw std::invalid_argument(
        fmt::format("a continuation must at least double the duration ({} steps done, {} planned)",
                    s_.forcing_step, fs.steps));
  // The longer trial's second half has not begun yet: its verdict window is empty here.
  s_.half.reset(bins_.count());
  s_.ruptures_half = 0;
}

void Engine::emit_series_row() {
  SeriesRow r;
  r.t = static_cast<double>(s_.step - s_.forcing_start) * dt_;
  r.F_e = plan_[s_.forcing_index].F_e;
  r.dvy = bins_.delta_vy(s_.interval);
  r.dvy_harmonic = s_.interval.samples > 0
                       ? s_.interval.harmonic_sum / static_cast<double>(s_.interval.samples)
                       : 0.0;
  r.bridges = s_.pairs.bridge_count();
  r.rupture_rate_per_disk =
      per_disk_rate(s_.ruptures_interval, static_cast<double>(series_steps_) * dt_);
  const Velocity2 v = centre_of_mass_velocity(s_, ff_.inv_mass());
  r.v_com_x = v.x;
  r.v_com_y = v.y;
  r.kinetic = kinetic_energy(s_, ff_.inv_mass());
  r.potential = ff_.measure(s_, environment()).potential;
  r.injected = s_.injected;
  r.dissipated = spec_.model.epsilon * static_cast<double>(s_.ruptures);
  r.drag_dissipated = s_.drag_work;
  r.bridge_loss = s_.bridge_loss;
  r.energy_residual =
      r.kinetic + r.potential + s_.bridge_loss + s_.drag_work - s_.injected - s_.energy_reference;
  s_.pending.series.push_back(r);
  const double throughput = s_.injected + s_.drag_work + std::fabs(s_.bridge_loss) +
                            spec_.model.epsilon * static_cast<double>(s_.size());
  const double relative = std::fabs(r.energy_residual) / throughput;
  if (!(relative <= spec_.guards.max_energy_error)) {
    fail(
        fmt::format("energy runaway: the energy balance is off by {:.3g} of the energy that "
                    "went through the system (guard guards.max_energy_error = {})",
                    relative, spec_.guards.max_energy_error));
  }
  s_.interval.reset(bins_.count());
  s_.ruptures_interval = 0;
}

void Engine::finish_forcing_step(bool early) {
  const ForcingStep& fs = plan_[s_.forcing_index];
  StepRow row;
  row.stage = fs.stage;
  row.kind = static_cast<std::int32_t>(fs.kind);
  row.F_e = fs.F_e;
  row.t_end = static_cast<double>(s_.step - s_.forcing_start) * dt_;
  row.t_start = row.t_end - static_cast<double>(s_.forcing_step) * dt_;
  const double half_tau = static_cast<double>(fs.steps - fs.steps / 2) * dt_;
  row.dvy_harmonic = s_.half.samples > 0
                         ? s_.half.harmonic_sum / static_cast<double>(s_.half.samples)
                         : std::nan("");
  double arrest_time = -1;
  if (early) {  // arrested over the whole early-stop window
    row.dvy = quiet_window_dvy();
    row.rupture_rate_per_disk = per_disk_rate(s_.quiet.window_ruptures, quiet_window_tau());
    row.arrested = static_cast<std::int32_t>(StepVerdict::kArrested);
    arrest_time = row.t_end - row.t_start - quiet_window_tau();
  } else {
    row.dvy = bins_.delta_vy(s_.half);
    row.rupture_rate_per_disk = per_disk_rate(s_.ruptures_half, half_tau);
    StepVerdict v = StepVerdict::kUndetermined;  // a bin at x = 0 or L/2 stayed empty
    if (std::isfinite(row.dvy)) {
      v = row.rupture_rate_per_disk < spec_.forcing.arrest_rupture_rate_per_disk &&
                  std::fabs(row.dvy) < spec_.forcing.arrest_dvy
              ? StepVerdict::kArrested
              : StepVerdict::kFluid;
    }
    row.arrested = static_cast<std::int32_t>(v);
  }
  row.v_y = bins_.mean_vy(s_.half);
  row.dvy_dx = bins_.shear_rate(row.v_y);
  row.n_small = bins_.density(s_.half.small_count, s_.half.samples);
  row.n_large = bins_.density(s_.half.large_count, s_.half.samples);
  s_.finished_steps.push_back({row.stage, row.kind, row.F_e, row.t_start, row.t_end, row.dvy,
                               row.dvy_harmonic, row.rupture_rate_per_disk, row.arrested,
                               arrest_time});
  s_.pending.steps.push_back(std::move(row));
  // A step that ends on a periodic snapshot's step has its frame already: one frame per step.
  // (That frame, taken before the continuation state is saved, is also the one a longer trial
  // holds there.)
  if (!periodic_snapshot_at(s_.step - s_.forcing_start, snapshot_steps_))
    s_.pending.snapshots.push_back(snapshot());

  // Next step; a ramp with stop_at_transition ends at its first change of state.
  std::size_t next = s_.forcing_index + 1;
  const auto& done = s_.finished_steps;
  if (fs.stop_at_transition && done.size() >= 2 && done[done.size() - 2].stage == fs.stage) {
    const bool was = done[done.size() - 2].arrested == 1, now = done.back().arrested == 1;
    const bool transition = fs.ramp_direction < 0 ? (!was && now) : (was && !now);
    if (transition) {
      while (next < plan_.size() && plan_[next].stage == fs.stage) ++next;
    }
  }
  ++s_.forcing_steps_done;
  if (next >= plan_.size()) {
    s_.phase = Phase::kDone;
    return;
  }
  s_.forcing_index = static_cast<std::uint32_t>(next);
  begin_forcing_step();
}

}  // namespace wetsim
