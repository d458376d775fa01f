// run.h5 in the H5MD layout. Rows are appended in place (a SWMR writer) and cut back on resume;
// see h5_run_file.h for the contract and h5_util.h for the mechanics.
#include "io/h5_run_file.h"

#include <fmt/format.h>

#include <initializer_list>
#include <type_traits>
#include <utility>

#include "contract/h5md_version.h"
#include "engine/forcing_plan.h"
#include "io/h5_util.h"
#include "model/disk_species.h"
#include "state/state.h"

namespace wetsim {
namespace {

using h5::fail;

// The layout: each table is a list of (dataset name, member of the row type).
template <class M>
struct MemberType;
template <class R, class T>
struct MemberType<T R::*> {
  using type = T;
};
template <class M>
using member_t = typename MemberType<M>::type;

template <class T>
struct IsVector : std::false_type {};
template <class T>
struct IsVector<std::vector<T>> : std::true_type {};

const std::string kSeries = "observables/series/", kSteps = "observables/steps/",
                  kProfiles = "observables/profiles/", kBridges = "connectivity/bridges/",
                  kParticles = "particles/all/";

// What a dataset or group holds: its `unit` and `description` attributes and, for integer
// codes, a `codes` attribute ("0 fluid, 1 arrested, -1 undetermined"). Each object's Doc sits
// where the object is declared or created, so that the file cannot describe a dataset it no
// longer holds.
struct Doc {
  const char* unit;
  const char* description;
  std::string (*codes)() = nullptr;
};

// The reduced units of docs/architecture.md ("The model"): lengths in D = R_s + R_l, time in
// tau, forces in F_c (masses in rho D^2, so energies in F_c D).
constexpr const char *kOne = "1", *kLength = "R_s + R_l", *kTime = "tau", *kForce = "F_c",
                     *kVelocity = "(R_s + R_l) / tau", *kRate = "1 / tau",
                     *kEnergy = "F_c (R_s + R_l)", *kDensity = "1 / (R_s + R_l)^2";
// Groups: members carry their own units; the h5md metadata holds no quantity at all.
constexpr const char *kMembers = "see members", *kNone = "none";

// "code name, code name, ...", the names being those the code itself prints (result.json).
std::string code_list(std::initializer_list<std::pair<std::int32_t, const char*>> codes) {
  std::string out;
  for (const auto& [code, name] : codes)
    out += fmt::format("{}{} {}", out.empty() ? "" : ", ", code, name);
  return out;
}
std::string step_kind_codes() {
  const auto c = [](StepKind k) { return std::pair{std::int32_t(k), step_kind_name(k)}; };
  return code_list({c(StepKind::kFixed), c(StepKind::kInitialHold), c(StepKind::kRampStep),
                    c(StepKind::kQuench)});
}
std::string verdict_codes() {
  const auto c = [](StepVerdict v) {
    return std::pair{std::int32_t(v), verdict_name(std::int32_t(v))};
  };
  return code_list(
      {c(StepVerdict::kFluid), c(StepVerdict::kArrested), c(StepVerdict::kUndetermined)});
}
std::string species_codes() {  // disk_species.h has no names for them: the docs' words
  return code_list({{kSmall, "small"}, {kLarge, "large"}});
}

template <class F>
void series_columns(F&& f) {  // under kSeries, one row per output.series_every
  f("t", &SeriesRow::t, Doc{kTime, "Time since the forcing began."});
  f("F_e", &SeriesRow::F_e, Doc{kForce, "Amplitude F_e of the field F_e cos(2 pi x / L) (Eq. 3)."});
  f("dvy", &SeriesRow::dvy,
    Doc{kVelocity,
        "Delta v_y (Eq. 6) from the column bins over the interval; NaN when a bin at x = 0 or L/2 "
        "stayed empty."});
  f("dvy_harmonic", &SeriesRow::dvy_harmonic,
    Doc{kVelocity,
        "(2/N) sum (v_y - <v_y>) cos(2 pi x / L) averaged over the interval, <v_y> the mean over "
        "disks."});
  f("bridges", &SeriesRow::bridges, Doc{kOne, "Number of live capillary bridges."});
  f("rupture_rate_per_disk", &SeriesRow::rupture_rate_per_disk,
    Doc{kRate, "Bridge ruptures per disk per tau over the interval."});
  f("v_com_x", &SeriesRow::v_com_x,
    Doc{kVelocity, "x of the mass-weighted centre-of-mass velocity."});
  f("v_com_y", &SeriesRow::v_com_y,
    Doc{kVelocity, "y of the mass-weighted centre-of-mass velocity."});
  f("kinetic", &SeriesRow::kinetic, Doc{kEnergy, "Kinetic energy of all disks."});
  f("potential", &SeriesRow::potential, Doc{kEnergy, "Repulsion plus bridge potential energy."});
  f("injected", &SeriesRow::injected,
    Doc{kEnergy, "Work done by the field since the forcing began."});
  f("dissipated", &SeriesRow::dissipated,
    Doc{kEnergy, "eps times the bridge ruptures since the forcing began."});
  f("drag_dissipated", &SeriesRow::drag_dissipated,
    Doc{kEnergy, "Work done against the drag since the forcing began."});
  f("bridge_loss", &SeriesRow::bridge_loss,
    Doc{kEnergy,
        "Mechanical energy lost at bridge events since the forcing began (F_c s at a rupture, -F_c "
        "s at a formation)."});
  f("energy_residual", &SeriesRow::energy_residual,
    Doc{kEnergy,
        "kinetic + potential + bridge_loss + drag_dissipated - injected, less its value when the "
        "forcing began: the integration error."});
}
template <class F>
void step_columns(F&& f) {  // under kSteps, one row per forcing step
  f("stage", &StepRow::stage, Doc{kOne, "Index of the step's stage in forcing.schedule."});
  f("kind", &StepRow::kind, Doc{kOne, "Kind of forcing step.", step_kind_codes});
  f("F_e", &StepRow::F_e, Doc{kForce, "Field amplitude F_e during the step."});
  f("t_start", &StepRow::t_start, Doc{kTime, "Time since the forcing began at the step's start."});
  f("t_end", &StepRow::t_end, Doc{kTime, "Time since the forcing began at the step's end."});
  f("dvy", &StepRow::dvy,
    Doc{kVelocity,
        "Delta v_y (Eq. 6) over the step's second half (or the early stop's window); NaN when a "
        "bin at x = 0 or L/2 stayed empty."});
  f("dvy_harmonic", &StepRow::dvy_harmonic,
    Doc{kVelocity, "The harmonic of series/dvy_harmonic over the step's second half."});
  f("rupture_rate_per_disk", &StepRow::rupture_rate_per_disk,
    Doc{kRate,
        "Bridge ruptures per disk per tau over the second half (or the early stop's window)."});
  f("arrested", &StepRow::arrested, Doc{kOne, "The step's verdict.", verdict_codes});
}
template <class F>
void profile_columns(F&& f) {  // under kProfiles, [T, B]: per step, per column bin
  f("v_y", &StepRow::v_y, Doc{kVelocity, "Mean v_y per column bin over the step's second half."});
  f("dvy_dx", &StepRow::dvy_dx,
    Doc{kRate, "Shear rate dv_y/dx per column bin (central differences of v_y)."});
  f("n_small", &StepRow::n_small,
    Doc{kDensity, "Number density of small disks per column bin over the step's second half."});
  f("n_large", &StepRow::n_large,
    Doc{kDensity, "Number density of large disks per column bin over the step's second half."});
}
template <class F>
void frame_elements(F&& f) {  // H5MD time-dependent elements under kParticles, value [F, N, 2]
  f("position", &SnapshotFrame::position,
    Doc{kLength, "Position (x, y) of each disk by id, wrapped into [0, L)."});
  f("velocity", &SnapshotFrame::velocity,
    Doc{kVelocity, "Velocity (v_x, v_y) of each disk by id."});
  f("image", &SnapshotFrame::image,
    Doc{kOne,
        "Periodic image counters (x, y) of each disk by id: the unwrapped position is position + "
        "image * L."});
}
// The step and time of every frame (each element's, and the bridges').
const Doc kFrameStep{kOne,
                     "Integration step of each snapshot frame, counted from the run's start."};
const Doc kFrameTime{kTime, "Time of each snapshot frame since the forcing began."};

// One member of every row; vector members are concatenated.
template <class Row, class M>
auto gather(const std::vector<Row>& rows, M m) {
  using T = member_t<M>;
  if constexpr (IsVector<T>::value) {
    T out;
    for (const auto& r : rows) out.insert(out.end(), (r.*m).begin(), (r.*m).end());
    return out;
  } else {
    std::vector<T> out;
    for (const auto& r : rows) out.push_back(r.*m);
    return out;
  }
}

struct Held {
  RowCounts counts;
  hsize_t n = 0;     // particles
  hsize_t bins = 0;  // profile bins
};

std::string describe(const RowCounts& c) {
  return fmt::format("{} series, {} step and {} snapshot rows", c.series, c.steps, c.snapshots);
}
bool operator==(const RowCounts& a, const RowCounts& b) {
  return a.series == b.series && a.steps == b.steps && a.snapshots == b.snapshots;
}

// The counts in the file, after checking that every dataset of a table has the same length.
Held held(const h5::File& f) {
  Held h;
  h.n = f.rows(kParticles + "radius");
  h.bins = f.rows(kProfiles + "x");
  const auto same = [&](const std::string& name, std::uint64_t want) {
    if (f.rows(name) != want)
      f.error(fmt::format("inconsistent file: {} holds {} rows, not {}", name, f.rows(name), want));
  };
  h.counts.series = f.rows(kSeries + "t");
  series_columns([&](const char* c, auto, const Doc&) { same(kSeries + c, h.counts.series); });
  h.counts.steps = f.rows(kSteps + "stage");
  step_columns([&](const char* c, auto, const Doc&) { same(kSteps + c, h.counts.steps); });
  profile_columns([&](const char* c, auto, const Doc&) { same(kProfiles + c, h.counts.steps); });
  const std::uint64_t frames = h.counts.snapshots = f.rows(kParticles + "position/step");
  frame_elements([&](const char* e, auto, const Doc&) {
    for (const char* c : {"/step", "/time", "/value"}) same(kParticles + e + c, frames);
  });
  same(kBridges + "step", frames);
  same(kBridges + "time", frames);
  same(kBridges + "offset", frames + 1);
  same(kBridges + "value", f.read<std::int64_t>(kBridges + "offset", frames, 1)[0]);
  return h;
}

Held held(const std::string& path) {
  h5::File f(path, path, h5::File::Mode::kRead);
  Held h = held(f);
  f.close();
  return h;
}

// Writes `d` onto the object `name`.
void document(h5::File& f, const std::string& name, const Doc& d) {
  f.describe(name, d.unit, d.description);
  if (d.codes) f.attr(name, "codes", d.codes());
}
void group(h5::File& f, std::string name, const Doc& d) {
  if (name.ends_with('/')) name.pop_back();  // the table prefixes (kSeries, ...) name groups
  f.group(name);
  document(f, name, d);
}
template <class T>
void fixed(h5::File& f, const std::string& name, const std::vector<T>& v, hsize_t rows,
           const Doc& d) {
  f.fixed(name, v, {rows});
  document(f, name, d);
}
template <class T>
void extendible(h5::File& f, const std::string& name, const std::vector<hsize_t>& inner,
                hsize_t chunk, const Doc& d) {
  f.extendible<T>(name, inner, chunk);
  document(f, name, d);
}

void create_root(h5::File& f, const RunFileHeader& h) {
  document(f, "/",
           Doc{kMembers,
               "One wetsim run: time series, per-step averages and profiles, and snapshot frames "
               "in the H5MD 1.1 layout; attribute spec holds the canonical spec, dt_used the time "
               "step the run took (tau), n_disks the number of disks."});
  f.attr("/", "spec", h.spec_json);
  f.attr("/", "creator", std::string("wetsim"));
  if (h.dt > 0) f.scalar_attr("/", "dt_used", h.dt);  // synthetic files (tests, benchmarks): none
  f.scalar_attr("/", "n_disks", std::int64_t(h.radius.size()));
}

void create_h5md(h5::File& f) {
  group(f, "h5md", Doc{kNone, "H5MD metadata: the version of the H5MD specification followed."});
  f.attr("h5md", "version", std::vector<std::int32_t>{wetcontract::kH5mdVersionMajor,
                                                    wetcontract::kH5mdVersionMinor});
  group(f, "h5md/author", Doc{kNone, "H5MD metadata: who wrote the file."});
  f.attr("h5md/author", "name", std::string("wetsim user"));
  group(f, "h5md/creator", Doc{kNone, "H5MD metadata: the program that wrote the file."});
  f.attr("h5md/creator", "name", std::string("wetsim"));
  f.attr("h5md/creator", "version", std::string("0.1"));
}

void create_particles(h5::File& f, const RunFileHeader& h) {
  const hsize_t n = h.radius.size();
  group(f, "particles", Doc{kMembers, "H5MD particles: the disks, in one group (all)."});
  group(f, kParticles,
        Doc{kMembers,
            "Every disk: the box, per-disk constants by id, and the snapshot frames as H5MD "
            "time-dependent elements."});
  group(f, kParticles + "box", Doc{kMembers, "The periodic square box (H5MD box)."});
  f.attr(kParticles + "box", "dimension", std::vector<std::int32_t>{2});
  f.attr(kParticles + "box", "boundary", {"periodic", "periodic"}, false);
  fixed(f, kParticles + "box/edges", std::vector<double>{h.L, h.L}, 2,
        Doc{kLength, "Side lengths (L, L) of the box."});
  fixed(f, kParticles + "radius", h.radius, n, Doc{kLength, "Radius of each disk, by id."});
  fixed(f, kParticles + "species", h.species, n,
        Doc{kOne, "Species of each disk, by id.", species_codes});
  std::vector<std::int32_t> ids(n);
  for (hsize_t i = 0; i < n; ++i) ids[i] = std::int32_t(i);
  fixed(f, kParticles + "id", ids, n, Doc{kOne, "Id of each disk (its index in every frame)."});
  frame_elements([&](const char* e, auto m, const Doc& d) {
    const std::string g = kParticles + e;
    group(f, g, d);
    extendible<std::int64_t>(f, g + "/step", {}, 64, kFrameStep);
    extendible<double>(f, g + "/time", {}, 64, kFrameTime);
    extendible<typename member_t<decltype(m)>::value_type>(f, g + "/value", {n, 2}, 1, d);
  });
}

void create_connectivity(h5::File& f) {
  group(f, "connectivity", Doc{kMembers, "H5MD connectivity: the liquid bridges."});
  group(f, "connectivity/bridges",
        Doc{kMembers,
            "Liquid bridges of every snapshot frame, as pairs of particle ids (lower id first, "
            "sorted). value holds the pairs of all frames one after the other; frame f's pairs are "
            "rows offset[f] to offset[f+1] (exclusive) of value. step and time are those of the "
            "frames."});
  extendible<std::int32_t>(
      f, kBridges + "value", {2}, 1024,
      Doc{kOne, "Bridged pairs of particle ids, all frames one after the other."});
  extendible<std::int64_t>(
      f, kBridges + "offset", {}, 64,
      Doc{kOne, "Frame f's pairs are rows offset[f] to offset[f+1] of value."});
  f.append(kBridges + "offset", std::vector<std::int64_t>{0}, 1);
  extendible<std::int64_t>(f, kBridges + "step", {}, 64, kFrameStep);
  extendible<double>(f, kBridges + "time", {}, 64, kFrameTime);
}

void create_observables(h5::File& f, const RunFileHeader& h) {
  const hsize_t bins = h.bin_centres.size();
  group(f, "observables", Doc{kMembers, "Measurements during the forcing."});
  group(f, kSeries, Doc{kMembers, "One row every output.series_every tau of the forcing."});
  series_columns([&](const char* c, auto m, const Doc& d) {
    extendible<member_t<decltype(m)>>(f, kSeries + c, {}, 1024, d);
  });
  group(f, kSteps, Doc{kMembers, "One row per forcing step: its averages and verdict."});
  step_columns([&](const char* c, auto m, const Doc& d) {
    extendible<member_t<decltype(m)>>(f, kSteps + c, {}, 64, d);
  });
  group(
      f, kProfiles,
      Doc{kMembers,
          "Column-bin profiles, one row per forcing step, one column per bin (bins cut along x)."});
  fixed(f, kProfiles + "x", h.bin_centres, bins, Doc{kLength, "x of each column bin's centre."});
  profile_columns([&](const char* c, auto, const Doc& d) {
    extendible<double>(f, kProfiles + c, {bins}, 64, d);
  });
}

}  // namespace

void h5_create_run_file(const std::string& path, const RunFileHeader& h) {
  h5::quiet();
  if (h.species.size() != h.radius.size())
    fail(path, fmt::format("{} species for {} radii", h.species.size(), h.radius.size()));
  h5::TmpGuard guard{path + ".tmp"};
  h5::File f(path, guard.tmp, h5::File::Mode::kCreate);
  create_root(f, h);
  create_h5md(f);
  create_particles(f, h);
  create_connectivity(f);
  create_observables(f, h);
  f.close();
  h5::commit(path, guard.tmp);
  guard.keep = true;
}

RowCounts h5_append(const std::string& path, const OutputBuffer& rows, const RowCounts& before,
                    AppendWay way) {
  h5::quiet();
  const auto expect_counts = [&](const Held& h) {
    if (!(h.counts == before))
      fail(path, fmt::format("run.h5 holds {}, expected {}", describe(h.counts), describe(before)));
  };
  if (rows.empty()) {  // still check that the file holds what the checkpoint will say
    expect_counts(held(path));
    return before;
  }
  const auto append = [&](h5::File& f) {
    const Held h = held(f);
    expect_counts(h);
    for (const StepRow& s : rows.steps)
      profile_columns([&](const char* c, auto m, const Doc&) {
        if ((s.*m).size() != h.bins)
          fail(path,
               fmt::format("step profile {} has {} bins, the file {}", c, (s.*m).size(), h.bins));
      });
    for (const SnapshotFrame& fr : rows.snapshots) {
      frame_elements([&](const char* e, auto m, const Doc&) {
        if ((fr.*m).size() != 2 * h.n)
          fail(path, fmt::format("snapshot {} of step {} holds {} values for {} particles", e,
                                 fr.step, (fr.*m).size(), h.n));
      });
      if (fr.bridges.size() % 2 != 0)
        fail(path, fmt::format("snapshot of step {}: odd bridge list", fr.step));
      for (std::int32_t id : fr.bridges)
        if (id < 0 || hsize_t(id) >= h.n)
          fail(path,
               fmt::format("snapshot of step {}: bridge to particle {} of {}", fr.step, id, h.n));
    }
    series_columns([&](const char* c, auto m, const Doc&) {
      f.append(kSeries + c, gather(rows.series, m), rows.series.size());
    });
    step_columns([&](const char* c, auto m, const Doc&) {
      f.append(kSteps + c, gather(rows.steps, m), rows.steps.size());
    });
    profile_columns([&](const char* c, auto m, const Doc&) {
      f.append(kProfiles + c, gather(rows.steps, m), rows.steps.size());
    });
    const hsize_t frames = rows.snapshots.size();
    const auto step = gather(rows.snapshots, &SnapshotFrame::step);
    const auto time = gather(rows.snapshots, &SnapshotFrame::time);
    frame_elements([&](const char* e, auto m, const Doc&) {
      f.append(kParticles + e + "/step", step, frames);
      f.append(kParticles + e + "/time", time, frames);
      f.append(kParticles + e + "/value", gather(rows.snapshots, m), frames);
    });
    std::int64_t end = f.read<std::int64_t>(kBridges + "offset", before.snapshots, 1)[0];
    std::vector<std::int64_t> offsets;
    for (const SnapshotFrame& fr : rows.snapshots)
      offsets.push_back(end += std::int64_t(fr.bridges.size() / 2));
    const auto pairs = gather(rows.snapshots, &SnapshotFrame::bridges);
    f.append(kBridges + "value", pairs, pairs.size() / 2);
    f.append(kBridges + "offset", offsets, frames);
    f.append(kBridges + "step", step, frames);
    f.append(kBridges + "time", time, frames);
  };
  if (way == AppendWay::kByCopy) {
    h5::rewrite(path, append);
  } else {
    h5::update(path, append);
  }
  return {before.series + rows.series.size(), before.steps + rows.steps.size(),
          before.snapshots + rows.snapshots.size()};
}

namespace {

// Refuses to cut `path` (holding `have`) back to counts it does not reach.
void check_cut(const std::string& path, const RowCounts& have, const RowCounts& c) {
  if (have.series < c.series || have.steps < c.steps || have.snapshots < c.snapshots)
    fail(path,
         fmt::format("cannot cut back to {}: the file holds only {}", describe(c), describe(have)));
}

// Every row dataset of an open file with its length at counts `c`, and the table it belongs
// to (for messages). bridges/value comes last: its length is read from the offsets, once fn
// has seen them (a check of the offsets' length then speaks before the read can fail).
template <class F>
void row_datasets(const h5::File& f, const RowCounts& c, F&& fn) {
  series_columns([&](const char* col, auto, const Doc&) { fn(kSeries + col, c.series, "series"); });
  step_columns([&](const char* col, auto, const Doc&) { fn(kSteps + col, c.steps, "step"); });
  profile_columns([&](const char* col, auto, const Doc&) { fn(kProfiles + col, c.steps, "step"); });
  frame_elements([&](const char* e, auto, const Doc&) {
    for (const char* col : {"/step", "/time", "/value"})
      fn(kParticles + e + col, c.snapshots, "snapshot");
  });
  for (const char* col : {"step", "time"}) fn(kBridges + col, c.snapshots, "snapshot");
  fn(kBridges + "offset", c.snapshots + 1, "bridge offset");
  fn(kBridges + "value", hsize_t(f.read<std::int64_t>(kBridges + "offset", c.snapshots, 1)[0]),
     "bridge");
}

// Every dataset of an open file cut back to `c` rows.
void cut_back(h5::File& f, const RowCounts& c) {
  row_datasets(f, c,
               [&](const std::string& name, hsize_t rows, const char*) { f.resize(name, rows); });
}

}  // namespace

void h5_truncate(const std::string& path, const RowCounts& c) {
  h5::quiet();
  // Rows past the checkpoint's counts may be torn (an append stopped by a kill or a full
  // disk): only what the checkpoint counts is checked, dataset by dataset.
  bool exact = true;
  {
    h5::File f(path, path, h5::File::Mode::kRead);
    row_datasets(f, c, [&](const std::string& name, hsize_t rows, const char* table) {
      const hsize_t have = f.rows(name);
      if (have < rows)
        fail(path, fmt::format("cannot cut back to {}: the file holds only {} {} rows ({})",
                               describe(c), have, table, name));
      exact = exact && have == rows;
    });
    f.close();
  }
  if (!exact) h5::update(path, [&](h5::File& f) { cut_back(f, c); });
}

// One copy of the source, changed in place and renamed over `path`.
void h5_continue_run_file(const std::string& source, const std::string& path,
                          const RowCounts& counts, const std::string& spec_json) {
  h5::quiet();
  check_cut(source, held(source).counts, counts);
  h5::TmpGuard guard{path + ".tmp"};
  h5::copy_file(source, guard.tmp);
  h5::File f(path, guard.tmp, h5::File::Mode::kWrite);
  f.delete_attr("/", "spec");
  f.attr("/", "spec", spec_json);
  cut_back(f, counts);
  f.close();
  h5::commit(path, guard.tmp);
  guard.keep = true;
}

void h5_copy_without_snapshots(const std::string& source, const std::string& dest) {
  h5::quiet();
  RunFileHeader header;
  {
    const SnapshotReader reader(source);  // checks the layout; reads the per-disk constants
    header = reader.header();
    for (std::size_t k = 0; k < reader.ids().size(); ++k)
      if (reader.ids()[k] != std::int32_t(k)) fail(source, "disk ids are not 0..N-1");
  }
  h5::File in(source, source, h5::File::Mode::kRead);
  const Held h = held(in);
  // dt_used is written only by runs (synthetic files have none); read it as stored.
  if (H5Aexists_by_name(in.id(), "/", "dt_used", H5P_DEFAULT) > 0) {
    h5::Id a(in.check(H5Aopen_by_name(in.id(), "/", "dt_used", H5P_DEFAULT, H5P_DEFAULT),
                      "cannot open attribute dt_used"),
             H5Aclose);
    in.check(H5Aread(a, H5T_NATIVE_DOUBLE, &header.dt), "cannot read attribute dt_used");
  }
  h5_create_run_file(dest, header);
  h5::File out(dest, dest, h5::File::Mode::kWrite);
  const auto copy = [&](const std::string& name, auto element, hsize_t rows) {
    using T = decltype(element);
    if (rows > 0) out.append(name, in.read_all<T>(name), rows);
  };
  series_columns([&](const char* c, auto m, const Doc&) {
    copy(kSeries + c, member_t<decltype(m)>{}, h.counts.series);
  });
  step_columns([&](const char* c, auto m, const Doc&) {
    copy(kSteps + c, member_t<decltype(m)>{}, h.counts.steps);
  });
  profile_columns([&](const char* c, auto, const Doc&) { copy(kProfiles + c, 0.0, h.counts.steps); });
  out.close();
  in.close();
  h5::sync(dest, dest, false);
  const RowCounts copied = held(dest).counts;
  if (copied.series != h.counts.series || copied.steps != h.counts.steps || copied.snapshots != 0)
    fail(dest, fmt::format("the copy holds {}, not {} without snapshots", describe(copied),
                           describe(h.counts)));
}

RowCounts h5_verify(const std::string& path) {
  h5::quiet();
  h5::File f(path, path, h5::File::Mode::kRead);
  const Held h = held(f);
  const auto read = [&](const std::string& name) {  // in blocks: a long run's file is large
    const hsize_t rows = f.rows(name);
    for (hsize_t start = 0; start < rows; start += 4096)
      (void)f.read<double>(name, start, std::min<hsize_t>(4096, rows - start));
  };
  for (const char* fixed : {"box/edges", "radius", "species", "id"}) read(kParticles + fixed);
  read(kProfiles + "x");
  series_columns([&](const char* c, auto, const Doc&) { read(kSeries + c); });
  step_columns([&](const char* c, auto, const Doc&) { read(kSteps + c); });
  profile_columns([&](const char* c, auto, const Doc&) { read(kProfiles + c); });
  frame_elements([&](const char* e, auto, const Doc&) {
    for (const char* c : {"/step", "/time", "/value"}) read(kParticles + e + c);
  });
  for (const char* c : {"value", "offset", "step", "time"}) read(kBridges + c);
  (void)f.read_attr("/", "spec");
  f.close();
  return h.counts;
}

RunTable h5_read_table(const std::string& path, bool steps) {
  h5::quiet();
  h5::File f(path, path, h5::File::Mode::kRead);
  (void)held(f);  // every column of the table holds the same number of rows
  RunTable t;
  const auto column = [&](const std::string& group, const char* name, const Doc& d) {
    t.names.push_back(name);
    t.units.push_back(d.unit);
    t.columns.push_back(f.read_all<double>(group + name));
  };
  if (steps) {
    step_columns([&](const char* c, auto, const Doc& d) { column(kSteps, c, d); });
  } else {
    series_columns([&](const char* c, auto, const Doc& d) { column(kSeries, c, d); });
  }
  f.close();
  return t;
}

RowCounts h5_counts(const std::string& path) {
  h5::quiet();
  return held(path).counts;
}

struct SnapshotReader::Impl {
  explicit Impl(const std::string& path) : f(path, path, h5::File::Mode::kRead) {}
  h5::File f;
  RunFileHeader header;
  std::vector<std::int32_t> ids;
  std::int64_t frames = 0;
};

SnapshotReader::SnapshotReader(const std::string& path) {
  h5::quiet();
  impl_ = std::make_unique<Impl>(path);
  const h5::File& f = impl_->f;
  impl_->frames = std::int64_t(held(f).counts.snapshots);
  RunFileHeader& h = impl_->header;
  h.L = f.read_all<double>(kParticles + "box/edges").at(0);
  h.radius = f.read_all<double>(kParticles + "radius");
  h.species = f.read_all<std::int32_t>(kParticles + "species");
  h.bin_centres = f.read_all<double>(kProfiles + "x");
  h.spec_json = f.read_attr("/", "spec");
  impl_->ids = f.read_all<std::int32_t>(kParticles + "id");
  if (h.species.size() != h.radius.size() || impl_->ids.size() != h.radius.size()) {
    f.error(fmt::format("inconsistent file: {} radii, {} species, {} ids", h.radius.size(),
                        h.species.size(), impl_->ids.size()));
  }
}

SnapshotReader::~SnapshotReader() = default;

const RunFileHeader& SnapshotReader::header() const { return impl_->header; }
const std::vector<std::int32_t>& SnapshotReader::ids() const { return impl_->ids; }
std::int64_t SnapshotReader::frames() const { return impl_->frames; }

std::vector<double> SnapshotReader::times() const {
  return impl_->f.read_all<double>(kParticles + "position/time");
}

SnapshotFrame SnapshotReader::frame(std::int64_t i) const {
  const h5::File& f = impl_->f;
  if (i < 0 || i >= impl_->frames)
    f.error(fmt::format("snapshot frame {} out of range: the file holds {} frames", i,
                        impl_->frames));
  SnapshotFrame s;
  const auto row = hsize_t(i);
  s.step = f.read<std::int64_t>(kParticles + "position/step", row, 1)[0];
  s.time = f.read<double>(kParticles + "position/time", row, 1)[0];
  s.position = f.read<double>(kParticles + "position/value", row, 1);
  s.velocity = f.read<double>(kParticles + "velocity/value", row, 1);
  // int64 in memory; HDF5 converts the int32 images of files written before format 3.
  s.image = f.read<std::int64_t>(kParticles + "image/value", row, 1);
  const auto off = f.read<std::int64_t>(kBridges + "offset", row, 2);
  if (off[1] < off[0]) f.error(fmt::format("inconsistent file: bridge offsets of frame {}", i));
  s.bridges =
      f.read<std::int32_t>(kBridges + "value", hsize_t(off[0]), hsize_t(off[1] - off[0]));
  return s;
}

StoredSnapshot h5_read_snapshot(const std::string& path, std::int64_t frame) {
  const SnapshotReader r(path);
  const std::int64_t i = frame == -1 ? r.frames() - 1 : frame;
  if (i < 0 || i >= r.frames())
    fail(path,
         fmt::format("snapshot frame {} out of range: the file holds {} frames", frame, r.frames()));
  StoredSnapshot s;
  s.header = r.header();
  s.frame = r.frame(i);
  return s;
}

}  // namespace wetsim
