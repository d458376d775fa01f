// Engine, part one: construction, the environment of each phase, the step loop, the phase
// changes of the preparation, and the guards.
#include "engine/engine.h"

#include <fmt/format.h>

#include <cmath>

#include "model/time_step.h"

namespace wetsim {
namespace {

// Tau between spatial sorts of the disks in memory: disks move about one diameter per tau in
// the fluidized state, so the order decays slowly; a sort costs about one list rebuild.
constexpr double kSortEvery = 20.0;

}  // namespace

InstabilityError::InstabilityError(std::uint64_t step_, double t, const std::string& cause_,
                                   double suggested)
    : std::runtime_error(
          suggested > 0
              ? fmt::format("numerical instability at step {} (t = {:.6g}): {}; try "
                            "numerics.dt = {:.3g}",
                            step_, t, cause_, suggested)
              : fmt::format("the run cannot go on at step {} (t = {:.6g}): {}", step_, t, cause_)),
      step(step_),
      cause(cause_),
      suggested_dt(suggested) {}

Engine::Engine(const RunSpec& spec)
    : spec_(spec),
      dt_(spec_time_step(spec)),
      constants_(spec.model, spec.numerics.skin),
      ff_(constants_, spec.model, spec.numerics),
      integrator_(
          make_integrator(spec.numerics.integrator, dt_, bridge_event_timing(spec.numerics))),
      plan_(make_forcing_plan(spec.forcing, dt_)),
      bins_(spec.model.L, spec.output.bin_width) {
  const PreparationParams& p = spec.preparation;
  inflate_steps_ = steps_for(p.inflation_time, dt_);
  relax_check_steps_ = steps_for(1.0, dt_);
  relax_max_steps_ = steps_for(p.relax_max_time, dt_);
  temper_steps_ = p.protocol == "II" ? steps_for(p.temper_time, dt_) : 0;
  sample_steps_ = steps_for(spec.output.sample_every, dt_);
  series_steps_ = steps_for(spec.output.series_every, dt_);
  sort_steps_ = steps_for(kSortEvery, dt_);
  snapshot_steps_ = spec.output.snapshot_every > 0 ? steps_for(spec.output.snapshot_every, dt_) : 0;
}

std::uint64_t Engine::planned_steps() const {
  std::uint64_t n = spec_.preparation.protocol == "snapshot" ? 0 : inflate_steps_ + temper_steps_;
  for (const ForcingStep& f : plan_) n += f.steps;
  return n;
}

Environment Engine::environment() const {
  Environment env;
  const double b = spec_.preparation.drag;
  switch (s_.phase) {
    case Phase::kInflate: {
      const double s0 = spec_.preparation.initial_scale;
      const double frac = std::min(
          1.0, static_cast<double>(s_.phase_step + 1) / static_cast<double>(inflate_steps_));
      env.radius_scale = s0 + (1.0 - s0) * frac;
      env.drag = b;
      env.bridges = false;
      break;
    }
    case Phase::kRelax:
      env.drag = b;
      env.bridges = false;
      break;
    case Phase::kTemper:
      env.drag = b;
      break;
    case Phase::kForcing:
    case Phase::kDone: {
      const ForcingStep& fs = plan_[std::min<std::size_t>(s_.forcing_index, plan_.size() - 1)];
      env.F_e = fs.F_e;
      env.drag = fs.drag;
      break;
    }
  }
  return env;
}

Engine::Stop Engine::advance(const std::function<bool()>& should_pause) {
  while (s_.phase != Phase::kDone) {
    if (should_pause && should_pause()) return Stop::kPaused;
    const PairForceSums sums = integrator_->step(s_, ff_, environment());
    ++s_.step;
    ++s_.phase_step;
    after_step(sums);
  }
  return Stop::kDone;
}

void Engine::after_step(const PairForceSums& sums) {
  check_guards(sums);
  if (s_.step % sort_steps_ == 0) ff_.reorder(s_);
  switch (s_.phase) {
    case Phase::kInflate:
      if (s_.phase_step >= inflate_steps_) {
        s_.phase = Phase::kRelax;
        s_.phase_step = 0;
      }
      break;
    case Phase::kRelax:
      if (s_.phase_step % relax_check_steps_ == 0) {
        const PairForceSums m = ff_.measure(s_, environment());
        const double ke = kinetic_energy(s_, ff_.inv_mass()) / static_cast<double>(s_.size());
        const PreparationParams& p = spec_.preparation;
        if (m.max_overlap < p.relax_max_overlap && ke < p.relax_max_kinetic) {
          s_.phase_step = 0;
          if (temper_steps_ > 0) {
            s_.phase = Phase::kTemper;
          } else {
            prepared();
          }
        } else if (s_.phase_step >= relax_max_steps_) {
          // Not a time-step problem: no smaller dt helps, so no dt is suggested.
          if (ke < p.relax_max_kinetic) {
            fail(fmt::format("the packing jammed during preparation: at rest (kinetic energy per "
                             "disk {:.3g}) with the largest overlap {:.3g} of R_i + R_j above "
                             "preparation.relax_max_overlap = {}; model.phi = {} is at or above "
                             "jamming for exponent {}. To start from this compressed packing "
                             "anyway, raise preparation.relax_max_overlap above {:.3g}",
                             ke, m.max_overlap, p.relax_max_overlap, spec_.model.phi,
                             spec_.model.exponent, m.max_overlap),
                 false);
          }
          fail(fmt::format("preparation did not relax within {} tau: largest overlap {:.3g} of "
                           "R_i + R_j (preparation.relax_max_overlap = {}), kinetic energy per "
                           "disk {:.3g} (preparation.relax_max_kinetic = {}). If the overlap "
                           "stays, model.phi = {} is at or above jamming for exponent {}: raise "
                           "preparation.relax_max_overlap; if the disks still move, raise "
                           "preparation.relax_max_time",
                           p.relax_max_time, m.max_overlap, p.relax_max_overlap, ke,
                           p.relax_max_kinetic, spec_.model.phi, spec_.model.exponent),
               false);
        }
      }
      break;
    case Phase::kTemper:
      if (s_.phase_step >= temper_steps_) prepared();
      break;
    case Phase::kForcing:
      forcing_bookkeeping(sums);
      break;
    case Phase::kDone:
      break;
  }
}

void Engine::prepared() {
  if (on_prepared_) on_prepared_(s_);
  enter_forcing();
}

void Engine::check_guards(const PairForceSums& sums) {
  const GuardParams& g = spec_.guards;
  if (!(sums.max_overlap <= g.max_overlap)) {
    fail(
        fmt::format("largest overlap {:.3g} of R_i + R_j exceeds guards.max_overlap = {} "
                    "(if a smaller dt does not help, the contacts are too soft for the load: "
                    "raise model.C)",
                    sums.max_overlap, g.max_overlap));
  }
  if (s_.phase == Phase::kForcing)
    s_.max_overlap_seen = std::max(s_.max_overlap_seen, sums.max_overlap);
  if (s_.step % sample_steps_ != 0) return;
  // In the centre-of-mass frame: a solidified packing of finite N feels a small net field
  // force F_e sum_i cos(2 pi x_i / L) (~ F_e sqrt(N) / 2) and so drifts along y ever faster as
  // a whole. That drift is physics of the model, harmless (relative motion, Delta v_y and the
  // energy balance are unaffected), and reached 10 per disk after 1e4 tau of a slow ramp up
  // at L = 18; only the motion relative to the centre of mass can run away numerically.
  const double total = kinetic_energy(s_, ff_.inv_mass());
  if (!std::isfinite(total)) fail("kinetic energy is not finite (NaN or overflow)");
  const double ke =
      (total - centre_of_mass_kinetic_energy(s_, ff_.inv_mass())) / static_cast<double>(s_.size());
  if (ke > g.max_kinetic_per_disk) {
    fail(
        fmt::format("energy runaway: kinetic energy per disk relative to the centre of mass "
                    "{:.3g} exceeds guards.max_kinetic_per_disk = {}",
                    ke, g.max_kinetic_per_disk));
  }
}

void Engine::fail(const std::string& cause, bool smaller_dt_helps) const {
  throw InstabilityError(s_.step, static_cast<double>(s_.step) * dt_, cause,
                         smaller_dt_helps ? 0.25 * dt_ : 0.0);
}

}  // namespace wetsim
