// Run specifications: parsing, canonical form and hash, files (docs/architecture.md, "The
// worker contract"). The refusals: test_spec_errors.cpp.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "spec/spec_json.h"

namespace wetsim {
namespace {

using nlohmann::json;

// The structs in run_spec.h have no operator==; compare field by field, doubles bit-exactly.
void expect_same(const RunSpec& a, const RunSpec& b) {
  EXPECT_EQ(a.model.phi, b.model.phi);
  EXPECT_EQ(a.model.epsilon, b.model.epsilon);
  EXPECT_EQ(a.model.L, b.model.L);
  EXPECT_EQ(a.model.exponent, b.model.exponent);
  EXPECT_EQ(a.model.C, b.model.C);
  EXPECT_EQ(a.model.radius_ratio, b.model.radius_ratio);
  EXPECT_EQ(a.model.capillary, b.model.capillary);
  EXPECT_EQ(a.numerics.integrator, b.numerics.integrator);
  EXPECT_EQ(a.numerics.dt, b.numerics.dt);
  EXPECT_EQ(a.numerics.skin, b.numerics.skin);
  EXPECT_EQ(a.numerics.check_neighbours, b.numerics.check_neighbours);
  EXPECT_EQ(a.guards.max_overlap, b.guards.max_overlap);
  EXPECT_EQ(a.guards.max_kinetic_per_disk, b.guards.max_kinetic_per_disk);
  const PreparationParams& p = a.preparation;
  const PreparationParams& q = b.preparation;
  EXPECT_EQ(p.protocol, q.protocol);
  EXPECT_EQ(p.seed, q.seed);
  EXPECT_EQ(p.drag, q.drag);
  EXPECT_EQ(p.initial_scale, q.initial_scale);
  EXPECT_EQ(p.inflation_time, q.inflation_time);
  EXPECT_EQ(p.relax_max_overlap, q.relax_max_overlap);
  EXPECT_EQ(p.relax_max_kinetic, q.relax_max_kinetic);
  EXPECT_EQ(p.relax_max_time, q.relax_max_time);
  EXPECT_EQ(p.temper_time, q.temper_time);
  EXPECT_EQ(p.snapshot_file, q.snapshot_file);
  EXPECT_EQ(p.snapshot_frame, q.snapshot_frame);
  ASSERT_EQ(a.forcing.stages.size(), b.forcing.stages.size());
  for (std::size_t i = 0; i < a.forcing.stages.size(); ++i) {
    const ForcingStage& s = a.forcing.stages[i];
    const ForcingStage& t = b.forcing.stages[i];
    SCOPED_TRACE("stage " + std::to_string(i));
    EXPECT_EQ(s.schedule, t.schedule);
    EXPECT_EQ(s.F_e, t.F_e);
    EXPECT_EQ(s.duration, t.duration);
    EXPECT_EQ(s.early_stop, t.early_stop);
    EXPECT_EQ(s.arrested_time, t.arrested_time);
    EXPECT_EQ(s.start, t.start);
    EXPECT_EQ(s.stop, t.stop);
    EXPECT_EQ(s.step, t.step);
    EXPECT_EQ(s.hold, t.hold);
    EXPECT_EQ(s.initial_hold, t.initial_hold);
    EXPECT_EQ(s.stop_at_transition, t.stop_at_transition);
    EXPECT_EQ(s.drag, t.drag);
  }
  EXPECT_EQ(a.forcing.arrest_rupture_rate_per_disk, b.forcing.arrest_rupture_rate_per_disk);
  EXPECT_EQ(a.forcing.arrest_dvy, b.forcing.arrest_dvy);
  EXPECT_EQ(a.output.series_every, b.output.series_every);
  EXPECT_EQ(a.output.bin_width, b.output.bin_width);
  EXPECT_EQ(a.output.sample_every, b.output.sample_every);
  EXPECT_EQ(a.output.snapshot_every, b.output.snapshot_every);
  EXPECT_EQ(a.checkpoint.every_seconds, b.checkpoint.every_seconds);
}

// A spec in which every field differs from its default, so that a field the writer forgot
// or the reader ignored shows up in the round trip.
json everything_changed() {
  return json::parse(R"({
    "spec_version": 3,
    "model": {"phi": 0.82, "epsilon": 0.05, "L": 40, "exponent": 1.5, "C": 200,
              "radius_ratio": 1.2, "capillary": false},
    "numerics": {"integrator": "gear5", "dt": 0.001, "skin": 0.25, "check_neighbours": true,
                 "bridge_events": "step"},
    "guards": {"max_overlap": 0.2, "max_kinetic_per_disk": 5},
    "preparation": {"protocol": "snapshot", "seed": 18446744073709551615, "drag": 2,
                    "initial_scale": 0.3, "inflation_time": 50, "relax_max_overlap": 2e-3,
                    "relax_max_kinetic": 1e-9, "relax_max_time": 3000, "temper_time": 100,
                    "snapshot_file": "runs/abc/run.h5", "snapshot_frame": 7},
    "forcing": {"arrest_rupture_rate_per_disk": 0.5, "arrest_dvy": 0.02, "schedule": [
      {"schedule": "quench", "duration": 50, "drag": 3, "F_e": 0.001},
      {"schedule": "ramp", "start": 0.004, "stop": 0.03, "step": 0.001, "hold": 200,
       "initial_hold": 0, "stop_at_transition": true},
      {"schedule": "fixed", "F_e": 0.01, "duration": 1000, "early_stop": true,
       "arrested_time": 100}]},
    "output": {"series_every": 2, "bin_width": 0.5, "sample_every": 0.1, "snapshot_every": 10},
    "checkpoint": {"every_seconds": 60}
  })");
}

TEST(SpecJson, EmptySpecGivesDefaultsAndOneRampStage) {
  const RunSpec s = spec_from_json(json::object());
  RunSpec expected;
  expected.forcing.stages = {ForcingStage{}};
  expect_same(s, expected);
}

TEST(SpecJson, DefaultsRoundTrip) {
  const RunSpec s = spec_from_json(json::object());
  expect_same(spec_from_json(spec_to_json(s)), s);
  EXPECT_EQ(canonical_spec_string(spec_from_json(spec_to_json(s))), canonical_spec_string(s));
  // A default-constructed RunSpec (no stages) means the same run as an empty spec.
  EXPECT_EQ(canonical_spec_string(RunSpec{}), canonical_spec_string(s));
}

TEST(SpecJson, EveryFieldRoundTrips) {
  const RunSpec s = spec_from_json(everything_changed());
  EXPECT_EQ(s.model.capillary, false);
  EXPECT_EQ(s.preparation.seed, 18446744073709551615ULL);
  ASSERT_EQ(s.forcing.stages.size(), 3u);
  EXPECT_EQ(s.forcing.stages[0].drag, 3.0);
  const RunSpec back = spec_from_json(spec_to_json(s));
  expect_same(back, s);
  EXPECT_EQ(spec_hash(back), spec_hash(s));
  EXPECT_NE(spec_hash(s), spec_hash(spec_from_json(json::object())));
}

TEST(SpecJson, CanonicalFormIsFullyPopulatedAndTyped) {
  const json j = spec_to_json(spec_from_json(json::object()));
  EXPECT_EQ(j.at("spec_version"), kSpecVersion);
  EXPECT_TRUE(j.at("model").at("L").is_number_float());
  EXPECT_TRUE(j.at("checkpoint").at("every_seconds").is_number_float());
  EXPECT_TRUE(j.at("preparation").at("seed").is_number_integer());
  EXPECT_FALSE(j.at("preparation").at("seed").is_number_float());
  EXPECT_TRUE(j.at("preparation").at("snapshot_frame").is_number_integer());
  EXPECT_EQ(j.at("model").size(), 7u);
  EXPECT_EQ(j.at("numerics").size(), 5u);
  EXPECT_EQ(j.at("numerics").at("bridge_events"), "exact");  // verlet's own, written resolved
  EXPECT_EQ(j.at("preparation").size(), 11u);
  const json& stages = j.at("forcing").at("schedule");
  ASSERT_TRUE(stages.is_array());
  ASSERT_EQ(stages.size(), 1u);
  // Only the ramp's own keys: no F_e, duration or drag of the other kinds.
  EXPECT_EQ(stages[0].size(), 7u);
  EXPECT_FALSE(stages[0].contains("F_e"));
  EXPECT_EQ(stages[0].at("schedule"), "ramp");
}

TEST(SpecJson, IntegerAndFloatSpellingsHashEqually) {
  const RunSpec a = spec_from_json(json::parse(R"({"model": {"L": 18}, "guards":
      {"max_kinetic_per_disk": 10}, "forcing": {"schedule": "ramp", "hold": 300}})"));
  const RunSpec b = spec_from_json(json::parse(R"({"model": {"L": 18.0}, "guards":
      {"max_kinetic_per_disk": 10.0}, "forcing": {"schedule": "ramp", "hold": 300.0}})"));
  EXPECT_EQ(canonical_spec_string(a), canonical_spec_string(b));
  EXPECT_EQ(spec_hash(a), spec_hash(b));
  // Also equal to the spec that does not mention them at all (they are the defaults).
  EXPECT_EQ(spec_hash(a), spec_hash(spec_from_json(json::object())));
}

TEST(SpecJson, NegativeZeroCanonicalisesAsZero) {
  const RunSpec a = spec_from_json(json::parse(R"({"numerics": {"dt": -0.0}})"));
  EXPECT_EQ(spec_hash(a), spec_hash(spec_from_json(json::object())));
}

TEST(SpecJson, ChangedValueChangesHash) {
  const RunSpec base = spec_from_json(json::object());
  const RunSpec phi = spec_from_json(json::parse(R"({"model": {"phi": 0.71}})"));
  const RunSpec seed = spec_from_json(json::parse(R"({"preparation": {"seed": 2}})"));
  EXPECT_NE(spec_hash(base), spec_hash(phi));
  EXPECT_NE(spec_hash(base), spec_hash(seed));
  EXPECT_NE(spec_hash(phi), spec_hash(seed));
}

// If this fails, the canonical form changed (a field added, renamed, a default changed, the
// number formatting changed): every run id of every existing study changes with it, so
// finished runs would be recomputed. Bump kSpecVersion deliberately and update the value.
TEST(SpecJson, GoldenHashOfDefaultSpec) {
  const RunSpec s = spec_from_json(json::object());
  EXPECT_EQ(spec_hash_hex(s), "17d7b591a4da466b");  // spec version 3 (issue 13: bridge_events)
  EXPECT_EQ(spec_hash_hex(s).size(), 16u);
}

TEST(SpecJson, HashHexIsZeroPaddedLowerCase) {
  const RunSpec s = spec_from_json(everything_changed());
  char expected[17];
  std::snprintf(expected, sizeof expected, "%016llx",
                static_cast<unsigned long long>(spec_hash(s)));
  EXPECT_EQ(spec_hash_hex(s), expected);
}

TEST(SpecJson, StringAndArrayScheduleAreEquivalent) {
  const RunSpec a = spec_from_json(json::parse(R"({"forcing": {"schedule": "fixed",
      "F_e": 0.01, "duration": 500, "early_stop": true, "arrest_dvy": 0.02}})"));
  const RunSpec b = spec_from_json(json::parse(R"({"forcing": {"arrest_dvy": 0.02,
      "schedule": [{"schedule": "fixed", "F_e": 0.01, "duration": 500, "early_stop": true}]}})"));
  expect_same(a, b);
  EXPECT_EQ(canonical_spec_string(a), canonical_spec_string(b));
  ASSERT_EQ(a.forcing.stages.size(), 1u);
  EXPECT_EQ(a.forcing.stages[0].schedule, "fixed");
  EXPECT_EQ(a.forcing.arrest_dvy, 0.02);
}

TEST(SpecJson, ForcingWithoutScheduleIsOneRamp) {
  const RunSpec s = spec_from_json(json::parse(R"({"forcing": {"hold": 100}})"));
  ASSERT_EQ(s.forcing.stages.size(), 1u);
  EXPECT_EQ(s.forcing.stages[0].schedule, "ramp");
  EXPECT_EQ(s.forcing.stages[0].hold, 100.0);
}

// The bits of a run depend on numerics.threads, so it is part of the run id, but only when it
// is not 1: every serial spec keeps the id it had before threads existed.
TEST(SpecJson, ThreadsEnterTheCanonicalFormOnlyWhenNotOne) {
  EXPECT_FALSE(spec_to_json(RunSpec{})["numerics"].contains("threads"));
  EXPECT_EQ(spec_hash(spec_from_json(json::parse(R"({"numerics": {"threads": 1}})"))),
            spec_hash(RunSpec{}));
  const RunSpec t = spec_from_json(json::parse(R"({"numerics": {"threads": 4}})"));
  EXPECT_EQ(t.numerics.threads, 4);
  EXPECT_EQ(spec_to_json(t)["numerics"]["threads"], 4);
  EXPECT_NE(spec_hash(t), spec_hash(RunSpec{}));
  EXPECT_EQ(spec_hash(spec_from_json(spec_to_json(t))), spec_hash(t));
}

// The pair loop changes the bits, so it is part of the run id, but only when it is not the
// half loop: every spec from before the full kernel keeps its id.
TEST(SpecJson, PairKernelEntersTheCanonicalFormOnlyWhenFull) {
  EXPECT_FALSE(spec_to_json(RunSpec{})["numerics"].contains("pair_kernel"));
  EXPECT_EQ(spec_hash(spec_from_json(json::parse(R"({"numerics": {"pair_kernel": "half"}})"))),
            spec_hash(RunSpec{}));
  const RunSpec f = spec_from_json(json::parse(R"({"numerics": {"pair_kernel": "full"}})"));
  EXPECT_EQ(f.numerics.pair_kernel, "full");
  EXPECT_EQ(spec_to_json(f)["numerics"]["pair_kernel"], "full");
  EXPECT_NE(spec_hash(f), spec_hash(RunSpec{}));
  EXPECT_EQ(spec_hash(spec_from_json(spec_to_json(f))), spec_hash(f));
}

// ---- Files ----

class SpecFile : public ::testing::Test {
 protected:
  void SetUp() override {
    // Unique per process and test: ctest runs the test cases of this file in parallel.
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("wetsim_spec_test_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

std::string file_error(const std::string& path) {
  try {
    spec_from_file(path);
  } catch (const SpecError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SpecError for " << path;
  return "";
}

TEST_F(SpecFile, MissingFileIsNamed) {
  const std::string path = (dir_ / "nope.json").string();
  const std::string e = file_error(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("No such file"), std::string::npos) << e;
  EXPECT_NE(file_error(dir_.string()).find("is a directory"), std::string::npos);
}

TEST_F(SpecFile, MalformedJsonIsNamedWithParserReason) {
  const std::string path = write("bad.json", "{\"model\": {\"phi\": 0.7,}}");
  const std::string e = file_error(path);
  EXPECT_NE(e.find(path), std::string::npos) << e;
  EXPECT_NE(e.find("parse error"), std::string::npos) << e;
}

TEST_F(SpecFile, ValidFileParsesAndValidationErrorsPassThrough) {
  const RunSpec s = spec_from_file(write("ok.json", R"({"model": {"phi": 0.8}})"));
  EXPECT_EQ(s.model.phi, 0.8);
  EXPECT_EQ(file_error(write("range.json", R"({"model": {"phi": 0.95}})")),
            "spec: model.phi: out of range (got 0.95; allowed: 0 < phi < 0.9)");
  // The canonical string is itself a valid spec file describing the same run.
  const RunSpec t = spec_from_json(everything_changed());
  expect_same(spec_from_file(write("canon.json", canonical_spec_string(t))), t);
}

}  // namespace
}  // namespace wetsim
