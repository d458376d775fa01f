// run.h5 in the H5MD layout. Rows are appended in place (a SWMR writer) and cut back on resume;
// see h5_run_file.h for the contract and h5_util.h for the mechanics.
#include "io/h5_run_file.h"

#include <fmt/format.h>

#include <type_traits>

#include "io/h5_util.h"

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

template <class F>
void series_columns(F&& f) {
  f("t", &SeriesRow::t);
  f("F_e", &SeriesRow::F_e);
  f("dvy", &SeriesRow::dvy);
  f("dvy_harmonic", &SeriesRow::dvy_harmonic);
  f("bridges", &SeriesRow::bridges);
  f("rupture_rate_per_disk", &SeriesRow::rupture_rate_per_disk);
  f("v_com_x", &SeriesRow::v_com_x);
  f("v_com_y", &SeriesRow::v_com_y);
  f("kinetic", &SeriesRow::kinetic);
  f("potential", &SeriesRow::potential);
  f("injected", &SeriesRow::injected);
  f("dissipated", &SeriesRow::dissipated);
  f("drag_dissipated", &SeriesRow::drag_dissipated);
  f("bridge_loss", &SeriesRow::bridge_loss);
  f("energy_residual", &SeriesRow::energy_residual);
}
template <class F>
void step_columns(F&& f) {  // under kSteps
  f("stage", &StepRow::stage);
  f("kind", &StepRow::kind);
  f("F_e", &StepRow::F_e);
  f("t_start", &StepRow::t_start);
  f("t_end", &StepRow::t_end);
  f("dvy", &StepRow::dvy);
  f("dvy_harmonic", &StepRow::dvy_harmonic);
  f("rupture_rate_per_disk", &StepRow::rupture_rate_per_disk);
  f("arrested", &StepRow::arrested);
}
template <class F>
void profile_columns(F&& f) {  // under kProfiles, [T, B]
  f("v_y", &StepRow::v_y);
  f("dvy_dx", &StepRow::dvy_dx);
  f("n_small", &StepRow::n_small);
  f("n_large", &StepRow::n_large);
}
template <class F>
void frame_elements(F&& f) {  // H5MD time-dependent elements under kParticles, value [F, N, 2]
  f("position", &SnapshotFrame::position);
  f("velocity", &SnapshotFrame::velocity);
  f("image", &SnapshotFrame::image);
}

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
  series_columns([&](const char* c, auto) { same(kSeries + c, h.counts.series); });
  h.counts.steps = f.rows(kSteps + "stage");
  step_columns([&](const char* c, auto) { same(kSteps + c, h.counts.steps); });
  profile_columns([&](const char* c, auto) { same(kProfiles + c, h.counts.steps); });
  const std::uint64_t frames = h.counts.snapshots = f.rows(kParticles + "position/step");
  frame_elements([&](const char* e, auto) {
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

}  // namespace

void h5_create_run_file(const std::string& path, const RunFileHeader& h) {
  h5::quiet();
  const hsize_t n = h.radius.size(), bins = h.bin_centres.size();
  if (h.species.size() != n)
    fail(path, fmt::format("{} species for {} radii", h.species.size(), n));
  h5::TmpGuard guard{path + ".tmp"};
  h5::File f(path, guard.tmp, h5::File::Mode::kCreate);
  f.attr("/", "spec", h.spec_json);
  f.attr("/", "creator", std::string("wetsim"));
  f.group("h5md");
  f.attr("h5md", "version", std::vector<std::int32_t>{1, 1});
  f.group("h5md/author");
  f.attr("h5md/author", "name", std::string("wetsim user"));
  f.group("h5md/creator");
  f.attr("h5md/creator", "name", std::string("wetsim"));
  f.attr("h5md/creator", "version", std::string("0.1"));
  f.group(kParticles + "box");
  f.attr(kParticles + "box", "dimension", std::vector<std::int32_t>{2});
  f.attr(kParticles + "box", "boundary", {"periodic", "periodic"}, false);
  f.fixed(kParticles + "box/edges", std::vector<double>{h.L, h.L}, {2});
  f.fixed(kParticles + "radius", h.radius, {n});
  f.fixed(kParticles + "species", h.species, {n});
  std::vector<std::int32_t> ids(n);
  for (hsize_t i = 0; i < n; ++i) ids[i] = std::int32_t(i);
  f.fixed(kParticles + "id", ids, {n});
  frame_elements([&](const char* e, auto m) {
    f.extendible<std::int64_t>(kParticles + e + "/step", {}, 64);
    f.extendible<double>(kParticles + e + "/time", {}, 64);
    f.extendible<typename member_t<decltype(m)>::value_type>(kParticles + e + "/value", {n, 2}, 1);
  });
  f.group("connectivity/bridges");
  f.attr("connectivity/bridges", "description",
         std::string("Liquid bridges of every snapshot frame, as pairs of particle ids (lower id "
                     "first, sorted). value holds the pairs of all frames one after the other; "
                     "frame f's pairs are rows offset[f] to offset[f+1] (exclusive) of value. "
                     "step and time are those of the frames."));
  f.extendible<std::int32_t>(kBridges + "value", {2}, 1024);
  f.extendible<std::int64_t>(kBridges + "offset", {}, 64);
  f.append(kBridges + "offset", std::vector<std::int64_t>{0}, 1);
  f.extendible<std::int64_t>(kBridges + "step", {}, 64);
  f.extendible<double>(kBridges + "time", {}, 64);
  series_columns(
      [&](const char* c, auto m) { f.extendible<member_t<decltype(m)>>(kSeries + c, {}, 1024); });
  step_columns(
      [&](const char* c, auto m) { f.extendible<member_t<decltype(m)>>(kSteps + c, {}, 64); });
  f.fixed(kProfiles + "x", h.bin_centres, {bins});
  profile_columns([&](const char* c, auto) { f.extendible<double>(kProfiles + c, {bins}, 64); });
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
      profile_columns([&](const char* c, auto m) {
        if ((s.*m).size() != h.bins)
          fail(path,
               fmt::format("step profile {} has {} bins, the file {}", c, (s.*m).size(), h.bins));
      });
    for (const SnapshotFrame& fr : rows.snapshots) {
      frame_elements([&](const char* e, auto m) {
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
    series_columns([&](const char* c, auto m) {
      f.append(kSeries + c, gather(rows.series, m), rows.series.size());
    });
    step_columns([&](const char* c, auto m) {
      f.append(kSteps + c, gather(rows.steps, m), rows.steps.size());
    });
    profile_columns([&](const char* c, auto m) {
      f.append(kProfiles + c, gather(rows.steps, m), rows.steps.size());
    });
    const hsize_t frames = rows.snapshots.size();
    const auto step = gather(rows.snapshots, &SnapshotFrame::step);
    const auto time = gather(rows.snapshots, &SnapshotFrame::time);
    frame_elements([&](const char* e, auto m) {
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
  series_columns([&](const char* col, auto) { fn(kSeries + col, c.series, "series"); });
  step_columns([&](const char* col, auto) { fn(kSteps + col, c.steps, "step"); });
  profile_columns([&](const char* col, auto) { fn(kProfiles + col, c.steps, "step"); });
  frame_elements([&](const char* e, auto) {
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
  series_columns([&](const char* c, auto) { read(kSeries + c); });
  step_columns([&](const char* c, auto) { read(kSteps + c); });
  profile_columns([&](const char* c, auto) { read(kProfiles + c); });
  frame_elements([&](const char* e, auto) {
    for (const char* c : {"/step", "/time", "/value"}) read(kParticles + e + c);
  });
  for (const char* c : {"value", "offset", "step", "time"}) read(kBridges + c);
  (void)f.read_attr("/", "spec");
  f.close();
  return h.counts;
}

RowCounts h5_counts(const std::string& path) {
  h5::quiet();
  return held(path).counts;
}

StoredSnapshot h5_read_snapshot(const std::string& path, std::int64_t frame) {
  h5::quiet();
  h5::File f(path, path, h5::File::Mode::kRead);
  const auto frames = std::int64_t(held(f).counts.snapshots);
  const std::int64_t i = frame == -1 ? frames - 1 : frame;
  if (i < 0 || i >= frames)
    fail(path,
         fmt::format("snapshot frame {} out of range: the file holds {} frames", frame, frames));
  StoredSnapshot s;
  s.header.L = f.read_all<double>(kParticles + "box/edges").at(0);
  s.header.radius = f.read_all<double>(kParticles + "radius");
  s.header.species = f.read_all<std::int32_t>(kParticles + "species");
  s.header.bin_centres = f.read_all<double>(kProfiles + "x");
  s.header.spec_json = f.read_attr("/", "spec");
  const auto row = hsize_t(i);
  s.frame.step = f.read<std::int64_t>(kParticles + "position/step", row, 1)[0];
  s.frame.time = f.read<double>(kParticles + "position/time", row, 1)[0];
  s.frame.position = f.read<double>(kParticles + "position/value", row, 1);
  s.frame.velocity = f.read<double>(kParticles + "velocity/value", row, 1);
  // int64 in memory; HDF5 converts the int32 images of files written before format 3.
  s.frame.image = f.read<std::int64_t>(kParticles + "image/value", row, 1);
  const auto off = f.read<std::int64_t>(kBridges + "offset", row, 2);
  s.frame.bridges =
      f.read<std::int32_t>(kBridges + "value", hsize_t(off[0]), hsize_t(off[1] - off[0]));
  f.close();
  return s;
}

}  // namespace wetsim
