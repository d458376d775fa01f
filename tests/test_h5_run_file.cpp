// run.h5: exact round trips, atomic append and truncate (a truncated and re-appended file holds
// bit for bit the datasets of an uninterrupted one), errors that name the file, H5MD via h5py,
// and a finished run's file describing itself (units, descriptions, codes, dt, one frame a step).
#include "io/h5_run_file.h"

#if __has_include(<hdf5/serial/hdf5.h>)
#include <hdf5/serial/hdf5.h>
#else
#include <hdf5.h>
#endif
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/engine.h"
#include "io/run_folder.h"
#include "small_runs.h"
#include "spec/spec_json.h"

namespace wetsim {
namespace {

namespace fs = std::filesystem;

constexpr int kN = 5;  // particles
constexpr int kB = 4;  // profile bins

RunFileHeader header() {
  RunFileHeader h;
  h.L = 12.345678901234567;
  for (int i = 0; i < kN; ++i) {
    h.radius.push_back(i % 2 ? 0.7 : 0.5 + 1e-13 * i);
    h.species.push_back(i % 2);
  }
  for (int b = 0; b < kB; ++b) h.bin_centres.push_back(h.L * (b + 0.5) / kB);
  h.spec_json = R"({"n":5,"name":"test \u00e9","protocol":"I"})";
  return h;
}

double value(int batch, int row, int col) {  // distinct, non-round values
  return std::sqrt(2.0 + batch) * (row + 1) + col / 7.0 + 1e-9 * row * col;
}

// Batch `b` holds `series` series rows, `steps` step rows and `frames` snapshot frames.
OutputBuffer batch(int b, int series, int steps, int frames) {
  OutputBuffer o;
  for (int r = 0; r < series; ++r) {
    SeriesRow s;
    s.t = value(b, r, 0);
    s.F_e = value(b, r, 1);
    s.dvy = r == 0 ? -0.0 : value(b, r, 2);
    s.dvy_harmonic = r == 1 ? std::numeric_limits<double>::quiet_NaN() : value(b, r, 3);
    s.bridges = 1000000000000LL * b + r;
    s.rupture_rate_per_disk = value(b, r, 5);
    s.v_com_x = value(b, r, 17);
    s.v_com_y = -value(b, r, 18);
    s.kinetic = value(b, r, 6);
    s.potential = -value(b, r, 7);
    s.injected = value(b, r, 8);
    s.dissipated = value(b, r, 9);
    s.drag_dissipated = value(b, r, 10);
    s.bridge_loss = value(b, r, 11);
    s.energy_residual = -value(b, r, 12);
    o.series.push_back(s);
  }
  for (int r = 0; r < steps; ++r) {
    StepRow s;
    s.stage = b;
    s.kind = r % 4;
    s.F_e = value(b, r, 11);
    s.t_start = value(b, r, 12);
    s.t_end = value(b, r, 13);
    s.dvy = value(b, r, 14);
    s.dvy_harmonic = value(b, r, 15);
    s.rupture_rate_per_disk = value(b, r, 16);
    s.arrested = r % 2;
    for (int k = 0; k < kB; ++k) {
      s.v_y.push_back(value(b, r, 20 + k));
      s.dvy_dx.push_back(value(b, r, 30 + k));
      s.n_small.push_back(value(b, r, 40 + k));
      s.n_large.push_back(value(b, r, 50 + k));
    }
    o.steps.push_back(s);
  }
  for (int r = 0; r < frames; ++r) {
    SnapshotFrame f;
    f.step = 1000 * b + 100 * r + 7;
    f.time = value(b, r, 60);
    for (int i = 0; i < 2 * kN; ++i) {
      f.position.push_back(value(b, r, 70 + i));
      f.velocity.push_back(-value(b, r, 90 + i));
      f.image.push_back((i % 3 - 1) * (b + r + 1));
    }
    for (int i = 0; i + 1 < kN; i += 1 + (b + r) % 2) {  // varying counts, one frame none
      if (b == 1 && r == 0) break;
      f.bridges.push_back(i);
      f.bridges.push_back(i + 1);
    }
    o.snapshots.push_back(f);
  }
  return o;
}

template <class T>
void expect_bits(const std::vector<T>& got, const std::vector<T>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  if (got.empty()) return;  // data() may be null
  EXPECT_EQ(std::memcmp(got.data(), want.data(), got.size() * sizeof(T)), 0) << what;
}

// Every dataset of a file: shape, type and raw bytes, keyed by path.
struct Dataset {
  std::vector<hsize_t> dims;
  H5T_class_t type_class = H5T_NO_CLASS;
  std::size_t type_size = 0;
  std::vector<unsigned char> bytes;
  bool operator==(const Dataset&) const = default;
};
using Dump = std::map<std::string, Dataset>;

herr_t visit(hid_t group, const char* name, const H5L_info_t*, void* out) {
  const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
  if (obj < 0) return -1;
  if (H5Iget_type(obj) == H5I_DATASET) {
    Dataset d;
    const hid_t space = H5Dget_space(obj), type = H5Dget_type(obj);
    const hid_t native = H5Tget_native_type(type, H5T_DIR_ASCEND);
    d.dims.resize(H5Sget_simple_extent_ndims(space));
    H5Sget_simple_extent_dims(space, d.dims.data(), nullptr);
    d.type_class = H5Tget_class(type);
    d.type_size = H5Tget_size(type);
    d.bytes.resize(H5Sget_simple_extent_npoints(space) * H5Tget_size(native));
    const herr_t rc =
        d.bytes.empty() ? 0 : H5Dread(obj, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, d.bytes.data());
    H5Tclose(native);
    H5Tclose(type);
    H5Sclose(space);
    (*static_cast<Dump*>(out))[name] = d;
    if (rc < 0) {
      H5Oclose(obj);
      return -1;
    }
  }
  H5Oclose(obj);
  return 0;
}

Dump dump(const std::string& path) {
  Dump out;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << path;
  if (file < 0) return out;
  EXPECT_GE(H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, visit, &out), 0);
  H5Fclose(file);
  return out;
}

template <class T>
std::vector<T> column(const Dump& d, const std::string& name) {
  const auto it = d.find(name);
  EXPECT_NE(it, d.end()) << name;
  if (it == d.end()) return {};
  EXPECT_EQ(it->second.bytes.size() % sizeof(T), 0u) << name;
  std::vector<T> v(it->second.bytes.size() / sizeof(T));
  std::memcpy(v.data(), it->second.bytes.data(), v.size() * sizeof(T));
  return v;
}

template <class Row, class M>
auto gather(const std::vector<const OutputBuffer*>& bufs, std::vector<Row> OutputBuffer::*rows,
            M Row::*m) {
  std::vector<M> v;
  for (const OutputBuffer* b : bufs)
    for (const Row& r : b->*rows) v.push_back(r.*m);
  return v;
}

void expect_frame(const SnapshotFrame& got, const SnapshotFrame& want) {
  EXPECT_EQ(got.step, want.step);
  expect_bits(std::vector<double>{got.time}, std::vector<double>{want.time}, "time");
  expect_bits(got.position, want.position, "position");
  expect_bits(got.velocity, want.velocity, "velocity");
  expect_bits(got.image, want.image, "image");
  expect_bits(got.bridges, want.bridges, "bridges");
}

bool same(const RowCounts& a, const RowCounts& b) {
  return a.series == b.series && a.steps == b.steps && a.snapshots == b.snapshots;
}

void expect_h5_error(const std::function<void()>& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no H5Error thrown";
  } catch (const H5Error& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

class H5RunFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wetsim_h5_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "run.h5").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Creates `path` and appends b1 then b2; returns the counts after each.
  std::pair<RowCounts, RowCounts> write_two(const std::string& path) {
    h5_create_run_file(path, header());
    const RowCounts c1 = h5_append(path, b1_, RowCounts{});
    const RowCounts c2 = h5_append(path, b2_, c1);
    return {c1, c2};
  }

  fs::path dir_;
  std::string path_;
  OutputBuffer b1_ = batch(0, 3, 2, 2), b2_ = batch(1, 4, 3, 2);
};

TEST_F(H5RunFile, CountsAfterCreateAndAppends) {
  h5_create_run_file(path_, header());
  EXPECT_TRUE(same(h5_counts(path_), RowCounts{}));
  const auto [c1, c2] = write_two(path_);
  EXPECT_TRUE(same(c1, RowCounts{3, 2, 2}));
  EXPECT_TRUE(same(c2, RowCounts{7, 5, 4}));
  EXPECT_TRUE(same(h5_counts(path_), c2));
  EXPECT_FALSE(fs::exists(path_ + ".tmp"));
}

TEST_F(H5RunFile, AppendedValuesReadBackBitwise) {
  write_two(path_);
  const Dump d = dump(path_);
  const std::vector<const OutputBuffer*> both{&b1_, &b2_};
  const auto series = [&](const char* name, auto m) {
    using T = std::remove_cvref_t<decltype(SeriesRow{}.*m)>;
    expect_bits(column<T>(d, std::string("observables/series/") + name),
                gather(both, &OutputBuffer::series, m), name);
  };
  series("t", &SeriesRow::t);
  series("F_e", &SeriesRow::F_e);
  series("dvy", &SeriesRow::dvy);                    // holds a -0.0
  series("dvy_harmonic", &SeriesRow::dvy_harmonic);  // holds a NaN
  series("bridges", &SeriesRow::bridges);
  series("rupture_rate_per_disk", &SeriesRow::rupture_rate_per_disk);
  series("v_com_x", &SeriesRow::v_com_x);
  series("v_com_y", &SeriesRow::v_com_y);
  series("kinetic", &SeriesRow::kinetic);
  series("potential", &SeriesRow::potential);
  series("injected", &SeriesRow::injected);
  series("dissipated", &SeriesRow::dissipated);
  series("drag_dissipated", &SeriesRow::drag_dissipated);
  series("bridge_loss", &SeriesRow::bridge_loss);
  series("energy_residual", &SeriesRow::energy_residual);
  const auto steps = [&](const char* name, auto m) {
    using T = std::remove_cvref_t<decltype(StepRow{}.*m)>;
    expect_bits(column<T>(d, std::string("observables/steps/") + name),
                gather(both, &OutputBuffer::steps, m), name);
  };
  steps("stage", &StepRow::stage);
  steps("kind", &StepRow::kind);
  steps("F_e", &StepRow::F_e);
  steps("t_start", &StepRow::t_start);
  steps("t_end", &StepRow::t_end);
  steps("dvy", &StepRow::dvy);
  steps("dvy_harmonic", &StepRow::dvy_harmonic);
  steps("rupture_rate_per_disk", &StepRow::rupture_rate_per_disk);
  steps("arrested", &StepRow::arrested);
  const auto profile = [&](const char* name, std::vector<double> StepRow::*m) {
    std::vector<double> want;
    for (const auto* b : both)
      for (const StepRow& r : b->steps) want.insert(want.end(), (r.*m).begin(), (r.*m).end());
    expect_bits(column<double>(d, std::string("observables/profiles/") + name), want, name);
  };
  profile("v_y", &StepRow::v_y);
  profile("dvy_dx", &StepRow::dvy_dx);
  profile("n_small", &StepRow::n_small);
  profile("n_large", &StepRow::n_large);
  EXPECT_EQ(d.at("observables/profiles/n_large").dims, (std::vector<hsize_t>{5, kB}));
  expect_bits(column<double>(d, "observables/profiles/x"), header().bin_centres, "x");
  expect_bits(column<std::int64_t>(d, "connectivity/bridges/offset"),
              std::vector<std::int64_t>{0, 4, 6, 6, 10}, "offset");
  EXPECT_EQ(d.at("particles/all/position/value").dims, (std::vector<hsize_t>{4, kN, 2}));
  expect_bits(column<std::int32_t>(d, "particles/all/id"), std::vector<std::int32_t>{0, 1, 2, 3, 4},
              "id");
  for (std::int64_t f = 0; f < 4; ++f) {
    SCOPED_TRACE(f);
    expect_frame(h5_read_snapshot(path_, f).frame, (f < 2 ? b1_ : b2_).snapshots[f % 2]);
  }
}

TEST_F(H5RunFile, ReadSnapshotFirstAndLast) {
  write_two(path_);
  const StoredSnapshot last = h5_read_snapshot(path_, -1);
  expect_frame(last.frame, b2_.snapshots.back());
  expect_frame(h5_read_snapshot(path_, 0).frame, b1_.snapshots.front());
  const RunFileHeader h = header();
  EXPECT_EQ(last.header.spec_json, h.spec_json);
  expect_bits(std::vector<double>{last.header.L}, std::vector<double>{h.L}, "L");
  expect_bits(last.header.radius, h.radius, "radius");
  expect_bits(last.header.species, h.species, "species");
  expect_bits(last.header.bin_centres, h.bin_centres, "bin_centres");
}

TEST_F(H5RunFile, TruncateThenReappendEqualsUninterrupted) {
  const std::string direct = (dir_ / "direct.h5").string();
  const auto [c1, c2] = write_two(direct);
  write_two(path_);
  h5_append(path_, batch(2, 2, 1, 1), c2);  // rows a crash would leave behind the checkpoint
  h5_truncate(path_, c1);
  EXPECT_TRUE(same(h5_counts(path_), c1));
  EXPECT_EQ(h5_read_snapshot(path_, -1).frame.step, b1_.snapshots.back().step);
  EXPECT_TRUE(same(h5_append(path_, b2_, c1), c2));
  const Dump a = dump(direct), b = dump(path_);
  EXPECT_EQ(a.size(), 46u);  // every dataset of the layout
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, ds] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(ds == b.at(name)) << name << " differs";
  }
  h5_truncate(path_, RowCounts{});  // all the way back
  EXPECT_TRUE(same(h5_counts(path_), RowCounts{}));
  EXPECT_EQ(dump(path_).at("connectivity/bridges/offset").dims, (std::vector<hsize_t>{1}));
  EXPECT_FALSE(fs::exists(path_ + ".tmp"));
}

TEST_F(H5RunFile, TruncateBeyondHeldRowsThrows) {
  const auto [c1, c2] = write_two(path_);
  const RowCounts more{c2.series, c2.steps, c2.snapshots + 1};
  expect_h5_error([&] { h5_truncate(path_, more); }, {path_, "4 snapshot rows"});
  EXPECT_TRUE(same(h5_counts(path_), c2));
}

TEST_F(H5RunFile, OutOfRangeFrameNamesFileAndCount) {
  write_two(path_);
  expect_h5_error([&] { h5_read_snapshot(path_, 4); }, {path_, "frame 4", "4 frames"});
  expect_h5_error([&] { h5_read_snapshot(path_, -2); }, {path_, "-2"});
  const std::string empty = (dir_ / "empty.h5").string();
  h5_create_run_file(empty, header());
  expect_h5_error([&] { h5_read_snapshot(empty, -1); }, {empty, "0 frames"});
}

TEST_F(H5RunFile, AppendWithWrongCountsThrowsAndLeavesFile) {
  // Not a structured binding: clang 14 (the TSan build) cannot capture one in a lambda.
  const RowCounts c1 = write_two(path_).first;
  const Dump before = dump(path_);
  expect_h5_error([&] { h5_append(path_, b2_, c1); }, {path_, "holds 7 series", "expected 3"});
  expect_h5_error([&] { h5_append(path_, OutputBuffer{}, c1); }, {path_, "expected"});
  EXPECT_TRUE(dump(path_) == before);
  EXPECT_FALSE(fs::exists(path_ + ".tmp"));
}

TEST_F(H5RunFile, AppendOfMisshapenRowsThrows) {
  const RowCounts c2 = write_two(path_).second;
  OutputBuffer bad = batch(3, 1, 0, 1);
  bad.snapshots[0].position.pop_back();
  expect_h5_error([&] { h5_append(path_, bad, c2); }, {path_, "position", "9 values"});
  bad = batch(3, 0, 1, 0);
  bad.steps[0].dvy_dx.push_back(1.0);
  expect_h5_error([&] { h5_append(path_, bad, c2); }, {path_, "dvy_dx", "5 bins"});
  bad = batch(3, 0, 0, 1);
  bad.snapshots[0].bridges = {0, kN};
  expect_h5_error([&] { h5_append(path_, bad, c2); }, {path_, "bridge"});
  EXPECT_TRUE(same(h5_counts(path_), c2));
}

TEST_F(H5RunFile, EmptyBufferLeavesFileUntouched) {
  const auto [c1, c2] = write_two(path_);
  struct stat before = {};
  struct stat after = {};
  ASSERT_EQ(::stat(path_.c_str(), &before), 0);
  EXPECT_TRUE(same(h5_append(path_, OutputBuffer{}, c2), c2));
  ASSERT_EQ(::stat(path_.c_str(), &after), 0);
  EXPECT_EQ(after.st_ino, before.st_ino);  // a rewrite would rename a new file into place
  EXPECT_EQ(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec);
  EXPECT_EQ(after.st_mtim.tv_sec, before.st_mtim.tv_sec);
}

TEST_F(H5RunFile, MissingOrGarbageFileNamesIt) {
  const std::string missing = (dir_ / "missing.h5").string();
  expect_h5_error([&] { h5_counts(missing); }, {missing});
  expect_h5_error([&] { h5_read_snapshot(missing, 0); }, {missing});
  expect_h5_error([&] { h5_append(missing, b1_, RowCounts{}); }, {missing});
  const std::string garbage = (dir_ / "garbage.h5").string();
  std::ofstream(garbage) << "this is not an HDF5 file\n";
  expect_h5_error([&] { h5_counts(garbage); }, {garbage, "HDF5"});
  expect_h5_error([&] { h5_truncate(garbage, RowCounts{}); }, {garbage});
  const std::string other = (dir_ / "other.h5").string();  // HDF5, but not a run file
  const hid_t f = H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  H5Fclose(f);
  expect_h5_error([&] { h5_counts(other); }, {other, "particles/all/radius"});
}

TEST_F(H5RunFile, LargeSpecAttributeRoundTrips) {
  RunFileHeader h = header();
  h.spec_json = "{\"pad\":\"" + std::string(200000, 'x') + "\"}";
  h5_create_run_file(path_, h);
  h5_append(path_, b1_, RowCounts{});
  EXPECT_EQ(h5_read_snapshot(path_, 0).header.spec_json, h.spec_json);
}

TEST_F(H5RunFile, ReadableByH5pyAsH5md) {
  if (std::system("/usr/bin/python3 -c 'import h5py' >/dev/null 2>&1") != 0)
    FAIL() << "no /usr/bin/python3 with h5py (Debian python3-h5py; scripts/setup.sh installs it)";
  const auto [c1, c2] = write_two(path_);
  const std::string cmd = std::string("/usr/bin/python3 ") + TEST_SOURCE_DIR + "/h5md_check.py '" +
                          path_ + "' " + std::to_string(c2.snapshots) + " " + std::to_string(kN) +
                          " " + std::to_string(c2.series) + " " + std::to_string(c2.steps) + " " +
                          std::to_string(kB);
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

// A finished run's run.h5, written by wetsim's own code path (run_new), once per test process.
// The small ramp then a fixed step: step ends at 12 and 18 tau fall on the 3-tau periodic
// snapshots, the case that used to write a frame twice. numerics.dt = 0: derived.
class FinishedRun : public ::testing::Test {
 protected:
  static RunSpec spec() {
    RunSpec s = testing::small_ramp_spec("verlet");
    s.forcing.stages.push_back(testing::fixed_stage(0.03, 2));
    return s;
  }
  static void SetUpTestSuite() {
    dir_ = testing::fresh_dir("h5_finished_run");
    const std::string spec_path = dir_ + "/spec_in.json";
    std::ofstream(spec_path) << spec_to_json(spec()).dump(2);
    RunOptions opt;
    opt.quiet = true;
    rc_ = run_new(spec_path, dir_ + "/run", opt);
    file_ = H5Fopen((dir_ + "/run/run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  static void TearDownTestSuite() {
    if (file_ >= 0) H5Fclose(file_);
    fs::remove_all(dir_);
  }
  void SetUp() override {
    ASSERT_EQ(rc_, 0);
    ASSERT_GE(file_, 0);
  }

  static inline std::string dir_;
  static inline int rc_ = -1;
  static inline hid_t file_ = -1;
};

// The string attribute `name` of `obj` ("" when it is missing).
std::string string_attr(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return "";
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT), t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  char* v = nullptr;
  std::string out;
  if (H5Aread(a, t, &v) >= 0 && v) out = v;
  H5free_memory(v);
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

// Every object of the file (the root as "/"), opened, with its path.
void for_each_object(hid_t file, const std::function<void(const std::string&, hid_t)>& fn) {
  fn("/", file);
  struct Visit {
    const std::function<void(const std::string&, hid_t)>* fn;
    static herr_t op(hid_t group, const char* name, const H5L_info_t*, void* d) {
      const hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
      if (obj < 0) return -1;
      (*static_cast<Visit*>(d)->fn)(name, obj);
      H5Oclose(obj);
      return 0;
    }
  } visit{&fn};
  EXPECT_GE(H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, Visit::op, &visit), 0);
}

std::vector<std::int64_t> int_dataset(hid_t obj) {
  const hid_t space = H5Dget_space(obj);
  std::vector<std::int64_t> v(H5Sget_simple_extent_npoints(space));
  if (!v.empty()) {
    EXPECT_GE(H5Dread(obj, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  }
  H5Sclose(space);
  return v;
}
std::vector<double> double_dataset(hid_t file, const std::string& name) {
  const hid_t d = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  const hid_t space = H5Dget_space(d);
  std::vector<double> v(H5Sget_simple_extent_npoints(space));
  if (!v.empty()) {
    EXPECT_GE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  }
  H5Sclose(space);
  H5Dclose(d);
  return v;
}

// "0 fluid, 1 arrested, -1 undetermined" as {0: fluid, 1: arrested, -1: undetermined}.
std::map<std::int64_t, std::string> parse_codes(const std::string& codes) {
  std::map<std::int64_t, std::string> out;
  std::istringstream in(codes);
  for (std::string item; std::getline(in, item, ',');) {
    std::istringstream one(item);
    std::int64_t code = 0;
    std::string name;
    if (one >> code >> name) out[code] = name;
  }
  return out;
}

TEST_F(FinishedRun, EveryDatasetAndGroupHasAUnitAndADescription) {
  int objects = 0;
  for_each_object(file_, [&](const std::string& name, hid_t obj) {
    ++objects;
    EXPECT_NE(string_attr(obj, "unit"), "") << name << " has no unit";
    EXPECT_NE(string_attr(obj, "description"), "") << name << " has no description";
  });
  EXPECT_EQ(objects, 1 + 15 + 46);                     // the root, 15 groups, 46 datasets
  EXPECT_EQ(string_attr(file_, "creator"), "wetsim");  // beside what was there before
}

TEST_F(FinishedRun, CodesNameEveryValueInTheData) {
  std::map<std::string, std::string> coded;
  for_each_object(file_, [&](const std::string& name, hid_t obj) {
    const std::string codes = string_attr(obj, "codes");
    if (codes.empty()) return;
    coded[name] = codes;
    ASSERT_EQ(H5Iget_type(obj), H5I_DATASET) << name;
    const auto names = parse_codes(codes);
    for (std::int64_t v : int_dataset(obj))
      EXPECT_TRUE(names.count(v)) << name << " holds " << v << ", not in \"" << codes << "\"";
  });
  for (const char* name :
       {"observables/steps/kind", "observables/steps/arrested", "particles/all/species"})
    EXPECT_TRUE(coded.count(name)) << name << " has no codes attribute";
  // The names are the code's own (result.json's words).
  EXPECT_EQ(parse_codes(coded["observables/steps/kind"]),
            (std::map<std::int64_t, std::string>{{0, step_kind_name(StepKind::kFixed)},
                                                 {1, step_kind_name(StepKind::kInitialHold)},
                                                 {2, step_kind_name(StepKind::kRampStep)},
                                                 {3, step_kind_name(StepKind::kQuench)}}));
  EXPECT_EQ(parse_codes(coded["observables/steps/arrested"]),
            (std::map<std::int64_t, std::string>{
                {0, verdict_name(0)}, {1, verdict_name(1)}, {-1, verdict_name(-1)}}));
}

TEST_F(FinishedRun, DtUsedIsTheEnginesForADerivedDt) {
  ASSERT_EQ(spec().numerics.dt, 0.0);  // "derive it"
  const Engine e(spec());
  ASSERT_GT(H5Aexists(file_, "dt_used"), 0) << "no dt_used attribute on the root";
  ASSERT_GT(H5Aexists(file_, "n_disks"), 0) << "no n_disks attribute on the root";
  double dt = 0;
  std::int64_t n = 0;
  const hid_t a = H5Aopen(file_, "dt_used", H5P_DEFAULT),
              b = H5Aopen(file_, "n_disks", H5P_DEFAULT);
  EXPECT_GE(H5Aread(a, H5T_NATIVE_DOUBLE, &dt), 0);
  EXPECT_GE(H5Aread(b, H5T_NATIVE_INT64, &n), 0);
  H5Aclose(a);
  H5Aclose(b);
  expect_bits(std::vector<double>{dt}, std::vector<double>{e.dt()}, "dt_used");
  EXPECT_EQ(n, Engine::disk_count(spec().model));
  EXPECT_EQ(std::size_t(n), double_dataset(file_, "particles/all/radius").size());
}

TEST_F(FinishedRun, EverySnapshotIsWrittenOnce) {
  for (const char* table : {"particles/all/position", "particles/all/velocity",
                            "particles/all/image", "connectivity/bridges"}) {
    SCOPED_TRACE(table);
    const hid_t d = H5Dopen2(file_, (std::string(table) + "/step").c_str(), H5P_DEFAULT);
    ASSERT_GE(d, 0);
    const std::vector<std::int64_t> steps = int_dataset(d);
    H5Dclose(d);
    const std::vector<double> times = double_dataset(file_, std::string(table) + "/time");
    ASSERT_GE(steps.size(), 8u);  // the forcing's start, 5 step ends, the 3-tau frames
    ASSERT_EQ(times.size(), steps.size());
    for (std::size_t f = 1; f < steps.size(); ++f) {
      EXPECT_LT(steps[f - 1], steps[f]) << "frames " << f - 1 << " and " << f;
      EXPECT_LT(times[f - 1], times[f]) << "frames " << f - 1 << " and " << f;
    }
  }
}

}  // namespace
}  // namespace wetsim
