// Trajectories held to recorded bits: the small ramp run (small_runs.h) on every pair kernel
// (the half loop serial and on two threads, the full-list kernel on its scalar, AVX2 and
// AVX-512 lanes), every bridge-event timing and both repulsion laws ends in exactly the state
// whose digest tests/data/trajectory_bits.csv records. The digests were written by the build
// before the bridge law became one lane-typed type (sim/model/bridge_law.h), so this is the
// proof that the change moved no bit; from now on it fails on any change that moves one.
// Regenerate the file only when bits are meant to change (say why in the commit):
//   WETSIM_TRAJECTORY_BITS_OUT=tests/data/trajectory_bits.csv build/tests/test_trajectory_bits
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "small_runs.h"

namespace wetsim {
namespace {

// FNV-1a over the bytes of everything a trajectory leaves behind.
struct Digest {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= c[k];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void add(const std::vector<T>& v) {
    const std::uint64_t n = v.size();
    bytes(&n, sizeof n);
    bytes(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void value(T v) {
    bytes(&v, sizeof v);
  }
};

std::string digest_of(const State& s) {
  Digest d;
  d.add(s.id);
  d.add(s.x);
  d.add(s.y);
  d.add(s.vx);
  d.add(s.vy);
  d.add(s.fx);
  d.add(s.fy);
  d.add(s.image_x);
  d.add(s.image_y);
  for (const auto& g : s.gear_x) d.add(g);
  for (const auto& g : s.gear_y) d.add(g);
  for (const IdPair& p : s.pairs.bridge_table(s.id)) {
    d.value(p.lo);
    d.value(p.hi);
  }
  d.value(s.step);
  d.value(s.ruptures);
  d.value(s.injected);
  d.value(s.drag_work);
  d.value(s.bridge_loss);
  d.value(s.max_overlap_seen);
  for (const StepSummary& st : s.finished_steps) {
    d.value(st.dvy);
    d.value(st.rupture_rate);
    d.value(st.arrested);
  }
  std::ostringstream hex;
  hex << std::hex << d.h;
  return hex.str();
}

struct Case {
  std::string integrator, bridge_events;
  double exponent;
  std::string kernel;  // "half" or "full"
  int threads;
  std::string key() const {
    std::ostringstream k;
    k << integrator << "," << bridge_events << "," << exponent << "," << kernel << "," << threads;
    return k.str();
  }
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.key(); }

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& [integrator, events] : {std::pair<std::string, std::string>{"verlet", "exact"},
                                           {"verlet", "step"},
                                           {"gear5", "step"}}) {
    for (double a : {0.5, 1.5}) {
      out.push_back({integrator, events, a, "half", 1});
      out.push_back({integrator, events, a, "half", 2});
      out.push_back({integrator, events, a, "full", 1});
    }
  }
  return out;
}

// The small ramp run cut to two forcing steps of a flowing packing: preparation, bridges
// switched on, a step of the ramp and its change (a second or two of a core per run).
State run(const Case& c, PairKernelLanes lanes) {
  RunSpec spec = testing::small_ramp_spec(c.integrator);
  spec.forcing.stages.resize(1);
  spec.forcing.stages[0].start = 0.3;  // far above F_s: the packing flows and bridges rupture
  spec.forcing.stages[0].stop = 0.2;
  spec.forcing.stages[0].step = 0.1;
  spec.forcing.stages[0].hold = 2;
  spec.forcing.stages[0].initial_hold = 2;
  spec.numerics.bridge_events = c.bridge_events;
  spec.model.exponent = c.exponent;
  spec.numerics.pair_kernel = c.kernel;
  spec.numerics.threads = c.threads;
  Engine e(spec);
  e.forces().set_lanes(lanes);
  e.initialise();
  e.advance([&] {
    e.state().pending.clear();
    return false;
  });
  return std::move(e.state());
}

std::map<std::string, std::string> recorded() {
  std::map<std::string, std::string> m;
  std::ifstream in(std::string(TEST_SOURCE_DIR) + "/data/trajectory_bits.csv");
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    const std::size_t cut = line.rfind(',');
    if (cut != std::string::npos) m[line.substr(0, cut)] = line.substr(cut + 1);
  }
  return m;
}

// The digests as this build makes them, case by case; with WETSIM_TRAJECTORY_BITS_OUT set, the
// file is written from them instead of read.
class TrajectoryBits : public ::testing::TestWithParam<Case> {};

TEST_P(TrajectoryBits, EndsInTheRecordedStateOnEveryBuildOfTheKernel) {
  ASSERT_TRUE(cpu_has_lanes(PairKernelLanes::kAvx512) && cpu_has_lanes(PairKernelLanes::kAvx2))
      << "this CPU lacks AVX-512 or AVX2: those lanes cannot be held to the recorded bits here";
  const Case& c = GetParam();
  const State s = run(c, PairKernelLanes::kScalar);
  ASSERT_GT(s.ruptures, 0u) << "a run without ruptures would not test the bridge law";
  const std::string got = digest_of(s);
  if (c.kernel == "full") {  // every build of the rows gives the scalar build's bits
    EXPECT_EQ(digest_of(run(c, PairKernelLanes::kAvx2)), got) << "avx2";
    EXPECT_EQ(digest_of(run(c, PairKernelLanes::kAvx512)), got) << "avx512";
  }
  if (const char* out = std::getenv("WETSIM_TRAJECTORY_BITS_OUT")) {
    const bool fresh = c.key() == cases().front().key();
    std::ofstream f(out, fresh ? std::ios::trunc : std::ios::app);
    if (fresh) f << "integrator,bridge_events,exponent,kernel,threads,digest\n";
    f << c.key() << "," << got << "\n";
    ASSERT_TRUE(f.good()) << out;
    return;
  }
  const std::map<std::string, std::string> want = recorded();
  ASSERT_EQ(want.size(), cases().size()) << "tests/data/trajectory_bits.csv";
  EXPECT_EQ(got, want.at(c.key()));
}

INSTANTIATE_TEST_SUITE_P(AllKernels, TrajectoryBits, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string n = i.param.key();
                           for (char& ch : n) {
                             if (ch == ',' || ch == '.') ch = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace wetsim
