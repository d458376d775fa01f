// Engine, part two: placing the disks, starting from a snapshot or a checkpoint, and what the
// engine hands to run.h5 (header and snapshot frames).
#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "engine/engine.h"

namespace wetsim {

int Engine::disk_count(const ModelParams& m) {
  const double n = m.phi * m.L * m.L / DiskSpecies::mean_area(m.radius_ratio);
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
  s_.dt = dt_;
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
        spec_.preparation.snapshot_file, snap.header.L, n, spec_.model.L, disk_count(spec_.model)));
  }
  s_ = State{};
  s_.rng = Rng(spec_.preparation.seed);
  s_.dt = dt_;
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
  if (spec_.preparation.velocity_noise > 0) add_velocity_noise(spec_.preparation.velocity_noise);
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

// Box-Muller pairs from the run's own generator (seeded by preparation.seed), in disk order,
// then the mass-weighted mean removed so that the kick adds no net momentum.
void Engine::add_velocity_noise(double sigma) {
  const std::size_t n = s_.size();
  std::vector<double> kick(2 * n);
  for (std::size_t k = 0; k < kick.size(); k += 2) {
    const double u1 = 1.0 - s_.rng.uniform();  // (0, 1]: the log is finite
    const double u2 = s_.rng.uniform();
    const double r = sigma * std::sqrt(-2.0 * std::log(u1));
    kick[k] = r * std::cos(2.0 * std::numbers::pi * u2);
    kick[k + 1] = r * std::sin(2.0 * std::numbers::pi * u2);
  }
  double px = 0, py = 0, mass = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double m = ff_.species().mass(s_.species[i]);
    px += m * kick[2 * i];
    py += m * kick[2 * i + 1];
    mass += m;
  }
  for (std::size_t i = 0; i < n; ++i) {
    s_.vx[i] += kick[2 * i] - px / mass;
    s_.vy[i] += kick[2 * i + 1] - py / mass;
  }
}

void Engine::restore(State s, const std::vector<IdPair>& bridges) {
  if (s.dt != dt_) {
    throw std::runtime_error(fmt::format(
        "the checkpoint was written with dt = {} but this wetsim takes dt = {} from the spec "
        "(numerics.dt = 0 derives it, and the rule changed); resume with the wetsim that "
        "started the run, or start it again",
        s.dt, dt_));
  }
  s_ = std::move(s);
  ff_.bind(s_);
  ff_.restore_list(s_, bridges);
}

void Engine::start_from_prepared(State s, const std::vector<IdPair>& bridges) {
  restore(std::move(s), bridges);
  s_.wall_seconds = 0;  // this run's own time from here
  enter_forcing();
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
  h.dt = dt_;  // numerics.dt = 0 means "derive it": the file records the value derived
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
