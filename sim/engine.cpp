#include "engine.h"

#include <cmath>
#include <fmt/format.h>

#include "time_step.h"

namespace wetsim {
namespace {

double chosen_dt(const RunSpec& spec) {
  if (spec.numerics.dt > 0) return spec.numerics.dt;
  const DiskSpecies sp(spec.model.radius_ratio, spec.model.C, spec.model.epsilon,
                       spec.numerics.skin);
  return default_time_step(sp, spec.model.exponent);
}

// Tau between spatial sorts of the disks in memory: disks move about one diameter per tau in
// the fluidized state, so the order decays slowly; a sort costs about one list rebuild.
constexpr double kSortEvery = 20.0;

}  // namespace

InstabilityError::InstabilityError(std::uint64_t step_, double t, const std::string& cause_,
                                   double suggested)
    : std::runtime_error(fmt::format("numerical instability at step {} (t = {:.6g}): {}; try "
                                     "numerics.dt = {:.3g}",
                                     step_, t, cause_, suggested)),
      step(step_),
      cause(cause_),
      suggested_dt(suggested) {}

Engine::Engine(const RunSpec& spec)
    : spec_(spec),
      dt_(chosen_dt(spec)),
      ff_(spec.model, spec.numerics),
      integrator_(make_integrator(spec.numerics.integrator, dt_)),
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
  snapshot_steps_ = spec.output.snapshot_every > 0 ? steps_for(spec.output.snapshot_every, dt_)
                                                   : 0;
}

int Engine::disk_count(const ModelParams& m) {
  const DiskSpecies sp(m.radius_ratio, m.C, m.epsilon, 0.0);
  const double n = m.phi * m.L * m.L / sp.mean_area();
  return 2 * static_cast<int>(std::lround(0.5 * n));
}

double Engine::phi_actual() const {
  return static_cast<double>(s_.size()) * ff_.species().mean_area() /
         (spec_.model.L * spec_.model.L);
}

void Engine::place_disks() {
  const int n = disk_count(spec_.model);
  const double L = spec_.model.L;
  const DiskSpecies& sp = ff_.species();
  s_ = State{};
  s_.rng = Rng(spec_.preparation.seed);
  s_.id.resize(n);
  s_.species.resize(n);
  s_.x.resize(n);
  s_.y.resize(n);
  // Random sequential addition at the initial (tiny) radii, so that inflation starts
  // without overlaps; at the initial area fraction phi * scale^2 it never stalls.
  const double scale = spec_.preparation.initial_scale;
  for (int i = 0; i < n; ++i) {
    s_.id[i] = i;
    s_.species[i] = i < n / 2 ? kSmall : kLarge;
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100000) fail("could not place the disks at the initial scale");
      const double xi = L * s_.rng.uniform(), yi = L * s_.rng.uniform();
      bool free = true;
      for (int j = 0; j < i && free; ++j) {
        const double dx = ff_.box().min_image(s_.x[j] - xi);
        const double dy = ff_.box().min_image(s_.y[j] - yi);
        const double sig = scale * sp.pair(s_.species[i], s_.species[j]).sigma;
        free = dx * dx + dy * dy > sig * sig;
      }
      if (free) {
        s_.x[i] = xi;
        s_.y[i] = yi;
        break;
      }
    }
  }
  s_.vx.assign(n, 0.0);
  s_.vy.assign(n, 0.0);
  s_.fx.assign(n, 0.0);
  s_.fy.assign(n, 0.0);
  s_.field_fy.assign(n, 0.0);
  s_.image_x.assign(n, 0);
  s_.image_y.assign(n, 0);
}

void Engine::initialise() {
  place_disks();
  ff_.bind(s_);
  ff_.rebuild(s_, false);
  s_.phase = Phase::kInflate;
  integrator_->start(s_, ff_, environment());
}

void Engine::initialise_from_snapshot(const StoredSnapshot& snap) {
  const int n = static_cast<int>(snap.header.radius.size());
  const DiskSpecies& sp = ff_.species();
  if (std::fabs(snap.header.L - spec_.model.L) > 1e-12 || n != disk_count(spec_.model)) {
    throw std::runtime_error(fmt::format(
        "{}: snapshot has L = {} and {} disks; the spec asks for L = {} and {} disks",
        spec_.preparation.snapshot_file, snap.header.L, n, spec_.model.L,
        disk_count(spec_.model)));
  }
  s_ = State{};
  s_.rng = Rng(spec_.preparation.seed);
  s_.id.resize(n);
  s_.species.assign(snap.header.species.begin(), snap.header.species.end());
  for (int i = 0; i < n; ++i) {
    s_.id[i] = i;
    if (std::fabs(snap.header.radius[i] - sp.radius(s_.species[i])) > 1e-12) {
      throw std::runtime_error(fmt::format("{}: radius of disk {} does not match the spec",
                                           spec_.preparation.snapshot_file, i));
    }
  }
  const SnapshotFrame& f = snap.frame;
  s_.x.resize(n);
  s_.y.resize(n);
  s_.vx.resize(n);
  s_.vy.resize(n);
  s_.image_x.resize(n);
  s_.image_y.resize(n);
  for (int i = 0; i < n; ++i) {
    s_.x[i] = f.position[2 * i];
    s_.y[i] = f.position[2 * i + 1];
    s_.vx[i] = f.velocity[2 * i];
    s_.vy[i] = f.velocity[2 * i + 1];
    s_.image_x[i] = f.image[2 * i];
    s_.image_y[i] = f.image[2 * i + 1];
  }
  s_.fx.assign(n, 0.0);
  s_.fy.assign(n, 0.0);
  s_.field_fy.assign(n, 0.0);
  ff_.bind(s_);
  ff_.rebuild(s_, false);
  std::vector<IdPair> bridges;
  for (std::size_t k = 0; k + 1 < f.bridges.size(); k += 2) {
    bridges.push_back({f.bridges[k], f.bridges[k + 1]});
  }
  s_.pairs.set_bridges(bridges, s_.id);
  enter_forcing();
  integrator_->start(s_, ff_, environment());
}

void Engine::restore(State s, const std::vector<IdPair>& bridges) {
  s_ = std::move(s);
  ff_.bind(s_);
  ff_.restore_list(s_, bridges);
}

Environment Engine::environment() const {
  Environment env;
  const double b = spec_.preparation.drag;
  switch (s_.phase) {
    case Phase::kInflate: {
      const double s0 = spec_.preparation.initial_scale;
      const double frac = std::min(1.0, static_cast<double>(s_.phase_step + 1) /
                                            static_cast<double>(inflate_steps_));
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
            enter_forcing();
          }
        } else if (s_.phase_step >= relax_max_steps_) {
          fail(fmt::format("preparation did not relax within {} tau (largest overlap {:.3g} of "
                           "R_i + R_j, kinetic energy per disk {:.3g}); phi = {} may be above "
                           "jamming, or raise preparation.relax_max_time",
                           p.relax_max_time, m.max_overlap, ke, spec_.model.phi));
        }
      }
      break;
    case Phase::kTemper:
      if (s_.phase_step >= temper_steps_) enter_forcing();
      break;
    case Phase::kForcing:
      forcing_bookkeeping(sums);
      break;
    case Phase::kDone:
      break;
  }
}

void Engine::check_guards(const PairForceSums& sums) {
  const GuardParams& g = spec_.guards;
  if (!(sums.max_overlap <= g.max_overlap)) {
    fail(fmt::format("largest overlap {:.3g} of R_i + R_j exceeds guards.max_overlap = {}",
                     sums.max_overlap, g.max_overlap));
  }
  if (s_.phase == Phase::kForcing) s_.max_overlap_seen = std::max(s_.max_overlap_seen,
                                                                  sums.max_overlap);
  if (s_.step % sample_steps_ != 0) return;
  const double ke = kinetic_energy(s_, ff_.inv_mass()) / static_cast<double>(s_.size());
  if (!std::isfinite(ke)) fail("kinetic energy is not finite (NaN or overflow)");
  if (ke > g.max_kinetic_per_disk) {
    fail(fmt::format("energy runaway: kinetic energy per disk {:.3g} exceeds "
                     "guards.max_kinetic_per_disk = {}",
                     ke, g.max_kinetic_per_disk));
  }
}

void Engine::fail(const std::string& cause) const {
  throw InstabilityError(s_.step, static_cast<double>(s_.step) * dt_, cause, 0.25 * dt_);
}

void Engine::enter_forcing() {
  s_.phase = Phase::kForcing;
  s_.phase_step = 0;
  s_.forcing_start = s_.step;
  s_.forcing_index = 0;
  s_.ruptures = 0;
  s_.injected = 0;
  s_.drag_work = 0;
  s_.bridge_loss = 0;
  s_.energy_reference =
      kinetic_energy(s_, ff_.inv_mass()) + ff_.measure(s_, environment()).potential;
  s_.interval.reset(bins_.count());
  s_.ruptures_interval = 0;
  s_.pending.snapshots.push_back(snapshot());
  begin_forcing_step();
}

void Engine::begin_forcing_step() {
  s_.forcing_step = 0;
  s_.half.reset(bins_.count());
  s_.ruptures_half = 0;
  s_.quiet_since = s_.step;
  s_.quiet_dvy_sum = 0;
  s_.quiet_samples = 0;
}

bool Engine::in_second_half() const {
  return s_.forcing_step > plan_[s_.forcing_index].steps / 2;
}

void Engine::forcing_bookkeeping(const PairForceSums& sums) {
  const ForcingStep& fs = plan_[s_.forcing_index];
  ++s_.forcing_step;
  const bool second_half = in_second_half();
  s_.ruptures += sums.ruptures;
  s_.bridge_loss += sums.bridge_loss;
  s_.ruptures_interval += sums.ruptures;
  if (second_half) s_.ruptures_half += sums.ruptures;
  if (sums.ruptures > 0) {
    s_.quiet_since = s_.step;
    s_.quiet_dvy_sum = 0;
    s_.quiet_samples = 0;
  }
  const std::uint64_t t_steps = s_.step - s_.forcing_start;
  if (t_steps % sample_steps_ == 0) {
    const double dvy = bins_.sample(s_, s_.interval, second_half ? &s_.half : nullptr);
    s_.quiet_dvy_sum += dvy;
    ++s_.quiet_samples;
  }
  if (t_steps % series_steps_ == 0) emit_series_row();
  if (snapshot_steps_ > 0 && t_steps % snapshot_steps_ == 0) {
    s_.pending.snapshots.push_back(snapshot());
  }
  const bool quiet = fs.early_stop && s_.step - s_.quiet_since >= fs.arrested_steps &&
                     s_.quiet_samples > 0 &&
                     std::fabs(s_.quiet_dvy_sum / static_cast<double>(s_.quiet_samples)) <
                         spec_.forcing.arrest_dvy;
  if (s_.forcing_step >= fs.steps || quiet) finish_forcing_step(quiet);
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
  r.rupture_rate = static_cast<double>(s_.ruptures_interval) /
                   (static_cast<double>(series_steps_) * dt_);
  r.kinetic = kinetic_energy(s_, ff_.inv_mass());
  r.potential = ff_.measure(s_, environment()).potential;
  r.injected = s_.injected;
  r.dissipated = spec_.model.epsilon * static_cast<double>(s_.ruptures);
  r.drag_dissipated = s_.drag_work;
  r.bridge_loss = s_.bridge_loss;
  r.energy_residual = r.kinetic + r.potential + s_.bridge_loss + s_.drag_work - s_.injected -
                      s_.energy_reference;
  s_.pending.series.push_back(r);
  const double throughput = s_.injected + s_.drag_work + std::fabs(s_.bridge_loss) +
                            spec_.model.epsilon * static_cast<double>(s_.size());
  const double relative = std::fabs(r.energy_residual) / throughput;
  if (!(relative <= spec_.guards.max_energy_error)) {
    fail(fmt::format("energy runaway: the energy balance is off by {:.3g} of the energy that "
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
  if (early) {  // arrested by the quiet-period test: no rupture for arrested_time
    row.dvy = s_.quiet_dvy_sum / static_cast<double>(s_.quiet_samples);
    row.rupture_rate = 0.0;
    row.arrested = 1;
  } else {
    row.dvy = bins_.delta_vy(s_.half);
    row.rupture_rate = static_cast<double>(s_.ruptures_half) / half_tau;
    row.arrested = row.rupture_rate < spec_.forcing.arrest_rupture_rate &&
                   std::fabs(row.dvy) < spec_.forcing.arrest_dvy;
  }
  row.v_y = bins_.mean_vy(s_.half);
  row.dvy_dx = bins_.shear_rate(row.v_y);
  row.n_small = bins_.density(s_.half.small_count, s_.half.samples);
  row.n_large = bins_.density(s_.half.large_count, s_.half.samples);
  s_.finished_steps.push_back({row.stage, row.kind, row.F_e, row.t_start, row.t_end, row.dvy,
                               row.dvy_harmonic, row.rupture_rate, row.arrested});
  s_.pending.steps.push_back(std::move(row));
  s_.pending.snapshots.push_back(snapshot());

  // Next step; a ramp with stop_at_transition ends at its first change of state.
  std::size_t next = s_.forcing_index + 1;
  const auto& done = s_.finished_steps;
  if (fs.stop_at_transition && done.size() >= 2 && done[done.size() - 2].stage == fs.stage) {
    const bool was = done[done.size() - 2].arrested, now = done.back().arrested;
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

RunFileHeader Engine::header(const std::string& spec_json) const {
  RunFileHeader h;
  h.L = spec_.model.L;
  const std::size_t n = s_.size();
  h.radius.resize(n);
  h.species.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    h.radius[s_.id[i]] = ff_.species().radius(s_.species[i]);
    h.species[s_.id[i]] = s_.species[i];
  }
  h.bin_centres = bins_.centres();
  h.spec_json = spec_json;
  return h;
}

SnapshotFrame Engine::snapshot() const {
  SnapshotFrame f;
  f.step = static_cast<std::int64_t>(s_.step);
  f.time = static_cast<double>(s_.step - s_.forcing_start) * dt_;
  const std::size_t n = s_.size();
  f.position.resize(2 * n);
  f.velocity.resize(2 * n);
  f.image.resize(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = 2 * static_cast<std::size_t>(s_.id[i]);
    double x = s_.x[i], y = s_.y[i];
    const int ix = ff_.box().wrap(x), iy = ff_.box().wrap(y);
    f.position[k] = x;
    f.position[k + 1] = y;
    f.velocity[k] = s_.vx[i];
    f.velocity[k + 1] = s_.vy[i];
    f.image[k] = s_.image_x[i] + ix;
    f.image[k + 1] = s_.image_y[i] + iy;
  }
  for (const IdPair& p : s_.pairs.bridge_table(s_.id)) {
    f.bridges.push_back(p.lo);
    f.bridges.push_back(p.hi);
  }
  return f;
}

}  // namespace wetsim
