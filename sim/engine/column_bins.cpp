#include "engine/column_bins.h"

#include <cmath>
#include <limits>

#include "model/cosine_field.h"

namespace wetsim {

ColumnBins::ColumnBins(double L, double bin_width) : L_(L) {
  n_ = 2 * static_cast<int>(std::lround(L / (2.0 * bin_width)));
  if (n_ < 2) n_ = 2;
  w_ = L / n_;
  inv_w_ = 1.0 / w_;
}

std::vector<double> ColumnBins::centres() const {
  std::vector<double> c(n_);
  for (int k = 0; k < n_; ++k) c[k] = k * w_;
  return c;
}

int ColumnBins::bin_of(double x) const {
  const int k = static_cast<int>(std::floor(x * inv_w_ + 0.5));
  return ((k % n_) + n_) % n_;
}

double ColumnBins::sample(const State& s, BinSums& a, BinSums* b) const {
  scratch_vy_.assign(n_, 0.0);
  scratch_n_.assign(n_, 0.0);
  const std::size_t n = s.size();
  // The harmonic is taken relative to the mean v_y: sum (v - <v>) c = sum v c - <v> sum c.
  // Without it a packing drifting as a whole (the net field force on finite N) shows a
  // harmonic of 2 v_com <cos> that grows with time while Delta v_y stays at zero.
  double harmonic = 0.0, sum_cos = 0.0, sum_vy = 0.0;
  const double inv_L = 1.0 / L_;
  for (std::size_t i = 0; i < n; ++i) {
    const int k = bin_of(s.x[i]);
    scratch_vy_[k] += s.vy[i];
    scratch_n_[k] += 1.0;
    (s.species[i] == kSmall ? a.small_count[k] : a.large_count[k]) += 1.0;
    if (b) (s.species[i] == kSmall ? b->small_count[k] : b->large_count[k]) += 1.0;
    const double c = cos_2pi(s.x[i] * inv_L);
    harmonic += s.vy[i] * c;
    sum_cos += c;
    sum_vy += s.vy[i];
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  harmonic = 2.0 * inv_n * (harmonic - sum_vy * inv_n * sum_cos);
  for (BinSums* w : {&a, b}) {
    if (!w) continue;
    for (int k = 0; k < n_; ++k) w->vy_sum[k] += scratch_vy_[k];
    w->harmonic_sum += harmonic;
    ++w->samples;
  }
  const int h = n_ / 2;
  if (scratch_n_[0] == 0 || scratch_n_[h] == 0) return std::numeric_limits<double>::quiet_NaN();
  return 0.5 * (scratch_vy_[0] / scratch_n_[0] - scratch_vy_[h] / scratch_n_[h]);
}

std::vector<double> ColumnBins::mean_vy(const BinSums& w) const {
  std::vector<double> v(n_, std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < n_; ++k) {
    const double c = w.small_count[k] + w.large_count[k];
    if (c > 0) v[k] = w.vy_sum[k] / c;
  }
  return v;
}

double ColumnBins::delta_vy(const BinSums& w) const {
  const std::vector<double> v = mean_vy(w);
  return 0.5 * (v[0] - v[n_ / 2]);
}

std::vector<double> ColumnBins::shear_rate(const std::vector<double>& vy) const {
  std::vector<double> g(n_);
  for (int k = 0; k < n_; ++k) {
    g[k] = (vy[(k + 1) % n_] - vy[(k + n_ - 1) % n_]) / (2.0 * w_);
  }
  return g;
}

std::vector<double> ColumnBins::density(const std::vector<double>& counts,
                                        std::uint64_t samples) const {
  std::vector<double> d(n_, std::numeric_limits<double>::quiet_NaN());
  if (samples == 0) return d;
  for (int k = 0; k < n_; ++k) d[k] = counts[k] / (static_cast<double>(samples) * w_ * L_);
  return d;
}

double kinetic_energy(const State& s, const double* inv_mass) {
  double e = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    e += 0.5 * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]) / inv_mass[i];
  }
  return e;
}

namespace {
struct Momentum {
  double px = 0, py = 0, mass = 0;
};
Momentum total_momentum(const State& s, const double* inv_mass) {
  Momentum p;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double mi = 1.0 / inv_mass[i];
    p.px += mi * s.vx[i];
    p.py += mi * s.vy[i];
    p.mass += mi;
  }
  return p;
}
}  // namespace

Velocity2 centre_of_mass_velocity(const State& s, const double* inv_mass) {
  const Momentum p = total_momentum(s, inv_mass);
  return p.mass > 0 ? Velocity2{p.px / p.mass, p.py / p.mass} : Velocity2{};
}

double centre_of_mass_kinetic_energy(const State& s, const double* inv_mass) {
  const Momentum p = total_momentum(s, inv_mass);
  return p.mass > 0 ? 0.5 * (p.px * p.px + p.py * p.py) / p.mass : 0.0;
}

}  // namespace wetsim
