// Checkpoints restore the exact state: a run paused, saved, loaded and continued ends bit for
// bit where the uninterrupted run ends, with the same output rows (OpenMM's contract). And a
// damaged or foreign checkpoint is refused with the file and the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "contract/checkpoint_header.h"
#include "contract/run_folder_files.h"
#include "engine/engine.h"
#include "io/checkpoint.h"
#include "small_runs.h"

namespace wetsim {
namespace {

using testing::fresh_dir;
using testing::small_ramp_spec;

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Everything a run produces, gathered as the engine hands it out.
struct Collected {
  std::vector<SeriesRow> series;
  std::vector<StepRow> steps;
  std::vector<SnapshotFrame> snapshots;
  void take(State& s) {
    series.insert(series.end(), s.pending.series.begin(), s.pending.series.end());
    steps.insert(steps.end(), s.pending.steps.begin(), s.pending.steps.end());
    snapshots.insert(snapshots.end(), s.pending.snapshots.begin(), s.pending.snapshots.end());
    s.pending.clear();
  }
};

void expect_same_state(const State& a, const State& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.y, b.y));
  EXPECT_TRUE(same_bits(a.vx, b.vx));
  EXPECT_TRUE(same_bits(a.vy, b.vy));
  EXPECT_TRUE(same_bits(a.fx, b.fx));
  EXPECT_TRUE(same_bits(a.fy, b.fy));
  for (int k = 0; k < 5; ++k) {
    EXPECT_TRUE(same_bits(a.gear_x[k], b.gear_x[k]));
    EXPECT_TRUE(same_bits(a.gear_y[k], b.gear_y[k]));
  }
  EXPECT_EQ(a.pairs.bridge_table(a.id), b.pairs.bridge_table(b.id));
  EXPECT_EQ(a.ruptures, b.ruptures);
  EXPECT_TRUE(same_bits(a.injected, b.injected));
  ASSERT_EQ(a.finished_steps.size(), b.finished_steps.size());
  for (std::size_t k = 0; k < a.finished_steps.size(); ++k) {
    EXPECT_TRUE(same_bits(a.finished_steps[k].dvy, b.finished_steps[k].dvy));
    EXPECT_EQ(a.finished_steps[k].arrested, b.finished_steps[k].arrested);
  }
}

void expect_same_output(const Collected& a, const Collected& b) {
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t k = 0; k < a.series.size(); ++k) {
    EXPECT_EQ(std::memcmp(&a.series[k], &b.series[k], sizeof(SeriesRow)), 0) << "series " << k;
  }
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_TRUE(same_bits(a.steps[k].dvy, b.steps[k].dvy));
    EXPECT_TRUE(same_bits(a.steps[k].v_y, b.steps[k].v_y));
    EXPECT_TRUE(same_bits(a.steps[k].n_small, b.steps[k].n_small));
  }
  ASSERT_EQ(a.snapshots.size(), b.snapshots.size());
  for (std::size_t k = 0; k < a.snapshots.size(); ++k) {
    EXPECT_TRUE(same_bits(a.snapshots[k].position, b.snapshots[k].position));
    EXPECT_TRUE(same_bits(a.snapshots[k].velocity, b.snapshots[k].velocity));
    EXPECT_EQ(a.snapshots[k].bridges, b.snapshots[k].bridges);
  }
}

// Runs to the end, collecting; if pause_at > 0, stops there, checkpoints to `dir`, restores
// into a new engine and finishes with that one.
State run(const RunSpec& spec, std::uint64_t pause_at, const std::string& dir, Collected& out,
          std::int64_t* bridges_at_pause = nullptr) {
  auto e = std::make_unique<Engine>(spec);
  e->initialise();
  if (pause_at > 0) {
    const Engine::Stop stop = e->advance([&] {
      out.take(e->state());
      return e->state().step >= pause_at;
    });
    EXPECT_EQ(stop, Engine::Stop::kPaused);
    out.take(e->state());
    if (bridges_at_pause) *bridges_at_pause = e->state().pairs.bridge_count();
    write_checkpoint(dir, e->state(), 42);
    std::vector<std::string> refused;
    LoadedCheckpoint c = load_latest_checkpoint(dir, 42, refused);
    EXPECT_TRUE(refused.empty());
    e = std::make_unique<Engine>(spec);  // a fresh process, as after a crash
    e->restore(std::move(c.state), c.bridges);
  }
  e->advance([&] {
    out.take(e->state());
    return false;
  });
  out.take(e->state());
  return std::move(e->state());
}

class CheckpointRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(CheckpointRoundTrip, MidRampWithBridgesIsBitForBit) {
  const RunSpec spec = small_ramp_spec(GetParam());
  Collected straight, resumed;
  const State a = run(spec, 0, "", straight);
  // Pause in the middle of the second ramp step of the first stage, bridges alive.
  Engine probe(spec);
  const std::uint64_t n_prep = 20000;  // at least the preparation; checked below
  std::int64_t bridges = 0;
  const std::uint64_t pause = a.forcing_start + steps_for(6.1, probe.dt()) / 64 * 64;
  ASSERT_GT(pause, n_prep / 10);
  const State b = run(spec, pause, fresh_dir("rt_" + GetParam()), resumed, &bridges);
  EXPECT_GT(bridges, 0);
  expect_same_state(a, b);
  expect_same_output(straight, resumed);
  EXPECT_EQ(a.phase, Phase::kDone);
  EXPECT_GT(straight.steps.size(), 3u);
}

TEST_P(CheckpointRoundTrip, DuringPreparationIsBitForBit) {
  const RunSpec spec = small_ramp_spec(GetParam());
  Collected straight, resumed;
  const State a = run(spec, 0, "", straight);
  const State b = run(spec, 64 * 40, fresh_dir("rt_prep_" + GetParam()), resumed);
  expect_same_state(a, b);
  expect_same_output(straight, resumed);
}

INSTANTIATE_TEST_SUITE_P(Integrators, CheckpointRoundTrip, ::testing::Values("verlet", "gear5"));

// A run on three threads repeats itself bit for bit, and resumes bit for bit.
TEST(CheckpointThreads, ThreadedRunRepeatsAndResumesBitForBit) {
  RunSpec spec = small_ramp_spec("verlet");
  spec.numerics.threads = 3;
  Collected first, second, resumed;
  const State a = run(spec, 0, "", first);
  const State b = run(spec, 0, "", second);
  expect_same_state(a, b);
  expect_same_output(first, second);
  Engine probe(spec);
  const std::uint64_t pause = a.forcing_start + steps_for(6.1, probe.dt()) / 64 * 64;
  const State c = run(spec, pause, fresh_dir("rt_threads"), resumed);
  expect_same_state(a, c);
  expect_same_output(first, resumed);
  EXPECT_EQ(a.phase, Phase::kDone);
}

// The full-list kernel (numerics.pair_kernel "full"): the run repeats and resumes bit for bit
// (the full list is rebuilt from the restored half list), its scalar lanes give the AVX-512
// lanes' run, and on three threads it is the serial run (its rows do not depend on the split).
TEST(CheckpointFullKernel, RepeatsResumesAndIsTheSameRunOnAnyLanesOrThreads) {
  RunSpec spec = small_ramp_spec("verlet");
  spec.numerics.pair_kernel = "full";
  Collected first, resumed, scalar_out, threaded_out;
  const State a = run(spec, 0, "", first);
  Engine probe(spec);
  const std::uint64_t pause = a.forcing_start + steps_for(6.1, probe.dt()) / 64 * 64;
  std::int64_t bridges = 0;
  const State b = run(spec, pause, fresh_dir("rt_full"), resumed, &bridges);
  EXPECT_GT(bridges, 0);
  expect_same_state(a, b);
  expect_same_output(first, resumed);
  EXPECT_EQ(a.phase, Phase::kDone);
  ASSERT_NE(pair_kernel_lanes(), PairKernelLanes::kScalar) << "no SIMD lanes to compare";
  Engine scalar(spec);
  scalar.forces().set_lanes(PairKernelLanes::kScalar);
  scalar.initialise();
  scalar.advance([&] {
    scalar_out.take(scalar.state());
    return false;
  });
  scalar_out.take(scalar.state());
  expect_same_state(a, scalar.state());
  expect_same_output(first, scalar_out);
  // Threads: the positions and forces are the serial run's. (The run's sums over disks, such
  // as the energy balance, are split by thread and may differ in the last bits, which is why
  // threads stays part of the spec.)
  RunSpec threaded = spec;
  threaded.numerics.threads = 3;
  const State t = run(threaded, 0, "", threaded_out);
  EXPECT_TRUE(same_bits(a.x, t.x));
  EXPECT_TRUE(same_bits(a.vy, t.vy));
  EXPECT_TRUE(same_bits(a.fx, t.fx));
  EXPECT_EQ(a.pairs.bridge_table(a.id), t.pairs.bridge_table(t.id));
  EXPECT_EQ(a.ruptures, t.ruptures);
}

// A checkpoint written at some step of the small run, for the corruption tests.
std::string checkpoint_of_small_run(const std::string& name) {
  const std::string dir = fresh_dir(name);
  Engine e(small_ramp_spec("verlet"));
  e.initialise();
  e.advance([&] {
    e.state().pending.clear();
    return e.state().step >= 6400;
  });
  e.state().pending.clear();
  write_checkpoint(dir, e.state(), 7);
  return dir;
}

void flip_byte(const std::string& path, std::size_t offset) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c;
  f.read(&c, 1);
  c ^= 0x10;
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&c, 1);
}

TEST(CheckpointFile, FlippedByteIsDetected) {
  const std::string dir = checkpoint_of_small_run("flip");
  const std::string file = dir + "/checkpoint.bin";
  EXPECT_NO_THROW(read_checkpoint(file, 7));
  const auto size = std::filesystem::file_size(file);
  for (std::size_t offset :
       {std::size_t{100}, static_cast<std::size_t>(size / 2), static_cast<std::size_t>(size - 3)}) {
    flip_byte(file, offset);
    try {
      read_checkpoint(file, 7);
      ADD_FAILURE() << "flipped byte at " << offset << " not detected";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    }
    flip_byte(file, offset);  // undo
  }
  EXPECT_NO_THROW(read_checkpoint(file, 7));
}

// The header as the driver reads it (contract/checkpoint_header.h, without the engine): the
// step and spec hash of the state written, and nothing from bytes that are not a header.
TEST(CheckpointFile, ContractHeaderGivesStepAndHashOfTheState) {
  const std::string dir = checkpoint_of_small_run("header");
  std::ifstream in(dir + "/" + wetcontract::kCheckpointFile, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  const auto h = wetcontract::decode_checkpoint_header(bytes.data(), bytes.size());
  ASSERT_TRUE(h.has_value());
  const LoadedCheckpoint c = read_checkpoint(dir + "/" + wetcontract::kCheckpointFile, 7);
  EXPECT_EQ(h->step, c.state.step);
  EXPECT_GE(h->step, 6400u);
  EXPECT_EQ(h->spec_hash, 7u);
  EXPECT_EQ(h->version, wetcontract::kCheckpointVersion);
  EXPECT_EQ(h->payload_size, bytes.size() - wetcontract::kCheckpointHeaderBytes - 8);
  const auto again = wetcontract::encode_checkpoint_header(*h);
  EXPECT_TRUE(std::equal(again.begin(), again.end(), bytes.begin()));  // same bytes back
  EXPECT_FALSE(wetcontract::decode_checkpoint_header(bytes.data(), 39).has_value());
  bytes[0] = 'X';
  EXPECT_FALSE(wetcontract::decode_checkpoint_header(bytes.data(), bytes.size()).has_value());
}

TEST(CheckpointFile, TruncatedFileIsDetected) {
  const std::string dir = checkpoint_of_small_run("trunc");
  const std::string file = dir + "/checkpoint.bin";
  const auto size = std::filesystem::file_size(file);
  for (auto keep : {size - 1, size / 2, std::uintmax_t{20}, std::uintmax_t{0}}) {
    std::filesystem::resize_file(file, keep);
    try {
      read_checkpoint(file, 7);
      ADD_FAILURE() << "truncation to " << keep << " bytes not detected";
    } catch (const CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
  }
}

TEST(CheckpointFile, ForeignSpecIsRefused) {
  const std::string dir = checkpoint_of_small_run("foreign");
  try {
    read_checkpoint(dir + "/checkpoint.bin", 8);
    ADD_FAILURE() << "checkpoint of another run accepted";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("another run"), std::string::npos) << e.what();
  }
}

TEST(CheckpointFile, NotACheckpointIsRefused) {
  const std::string dir = fresh_dir("garbage");
  std::ofstream(dir + "/checkpoint.bin") << "this is not a checkpoint, just some text....";
  std::vector<std::string> refused;
  EXPECT_THROW(load_latest_checkpoint(dir, 7, refused), CheckpointError);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_NE(refused[0].find("bad magic"), std::string::npos) << refused[0];
}

TEST(CheckpointFile, CorruptNewestFallsBackToPrevious) {
  const std::string dir = fresh_dir("fallback");
  Engine e(small_ramp_spec("verlet"));
  e.initialise();
  std::uint64_t first = 0;
  for (std::uint64_t at : {3200u, 6400u}) {
    e.advance([&] {
      e.state().pending.clear();
      return e.state().step >= at;
    });
    e.state().pending.clear();
    write_checkpoint(dir, e.state(), 7);
    if (first == 0) first = e.state().step;
  }
  std::vector<std::string> refused;
  EXPECT_EQ(load_latest_checkpoint(dir, 7, refused).state.step, e.state().step);
  flip_byte(dir + "/checkpoint.bin", 64);
  refused.clear();
  const LoadedCheckpoint c = load_latest_checkpoint(dir, 7, refused);
  EXPECT_EQ(c.state.step, first);
  EXPECT_NE(c.file.find("checkpoint.prev.bin"), std::string::npos);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_NE(refused[0].find("checkpoint.bin"), std::string::npos);
}

}  // namespace
}  // namespace wetsim

namespace wetsim {
namespace {

// A checkpoint carries the dt its run started with; an engine that would take another dt
// from the same spec (dt = 0: derived, and the rule may change between builds) refuses it.
TEST(CheckpointFile, StateWithAnotherTimeStepIsRefused) {
  const std::string dir = checkpoint_of_small_run("dt");
  LoadedCheckpoint c = read_checkpoint(dir + "/checkpoint.bin", 7);
  Engine e(testing::small_ramp_spec("verlet"));
  EXPECT_EQ(c.state.dt, e.dt());
  c.state.dt *= 2;
  try {
    e.restore(std::move(c.state), c.bridges);
    ADD_FAILURE() << "a state of another dt was accepted";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("dt ="), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace wetsim
