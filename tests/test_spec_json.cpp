// Run specifications: parsing, validation messages, canonical form and hash (docs/architecture.md,
// "The worker contract").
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

// The message of the SpecError that parsing `j` throws; fails the test if none is thrown.
std::string error_of(const json& j) {
  try {
    spec_from_json(j);
  } catch (const SpecError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SpecError for " << j.dump();
  return "";
}

// The spec (JSON text) is refused with a message that contains `fragment`.
void expect_refused(const char* spec, const std::string& fragment) {
  const std::string e = error_of(json::parse(spec));
  EXPECT_NE(e.find(fragment), std::string::npos) << spec << " -> " << e;
}

// A spec in which every field differs from its default, so that a field the writer forgot
// or the reader ignored shows up in the round trip.
json everything_changed() {
  return json::parse(R"({
    "spec_version": 2,
    "model": {"phi": 0.82, "epsilon": 0.05, "L": 40, "exponent": 1.5, "C": 200,
              "radius_ratio": 1.2, "capillary": false},
    "numerics": {"integrator": "gear5", "dt": 0.001, "skin": 0.25, "check_neighbours": true},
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
  EXPECT_EQ(j.at("numerics").size(), 4u);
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
  EXPECT_EQ(spec_hash_hex(s), "1c2ad71671668878");  // spec version 2 (issue 9)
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

// ---- Error messages ----

TEST(SpecJsonErrors, UnknownKeys) {
  EXPECT_EQ(error_of(json::parse(R"({"modle": {}})")),
            "spec: modle: unknown key (allowed: spec_version, model, numerics, guards, "
            "preparation, forcing, output, checkpoint)");
  EXPECT_EQ(error_of(json::parse(R"({"numerics": {"skni": 0.3}})")),
            "spec: numerics.skni: unknown key (allowed: integrator, dt, skin, check_neighbours, "
            "threads)");
  EXPECT_NE(error_of(json::parse(R"({"model": {"Phi": 0.7}})")).find("spec: model.Phi: unknown"),
            std::string::npos);
  // A ramp key in a fixed stage is unknown there.
  const std::string stage = error_of(json::parse(R"({"forcing": {"schedule": [
      {"schedule": "ramp"}, {"schedule": "fixed", "duration": 10, "hold": 3}]}})"));
  EXPECT_NE(stage.find("spec: forcing.schedule[1].hold: unknown key (allowed: schedule, F_e, "
                       "duration, early_stop, arrested_time)"),
            std::string::npos)
      << stage;
  // Stage keys beside an array schedule belong in the stages.
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"schedule": [{}], "hold": 3}})"))
                .find("spec: forcing.hold: unknown key"),
            std::string::npos);
}

TEST(SpecJsonErrors, WrongTypes) {
  EXPECT_EQ(error_of(json::parse(R"({"forcing": {"schedule": [{"schedule": "ramp"},
      {"schedule": "ramp", "hold": "300"}]}})")),
            "spec: forcing.schedule[1].hold: wrong type (got \"300\"; allowed: number > 0)");
  EXPECT_EQ(error_of(json::parse(R"({"model": {"capillary": 1}})")),
            "spec: model.capillary: wrong type (got 1; allowed: true or false)");
  EXPECT_EQ(error_of(json::parse(R"({"model": [1, 2]})")),
            "spec: model: wrong type (got [1,2]; allowed: object)");
  EXPECT_EQ(error_of(json::parse("[]")), "spec: (root): wrong type (got []; allowed: object)");
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"schedule": 3}})"))
                .find("spec: forcing.schedule: wrong type (got 3;"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"schedule": [3]}})"))
                .find("spec: forcing.schedule[0]: wrong type (got 3; allowed: object)"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"numerics": {"integrator": 5}})"))
                .find("numerics.integrator: wrong type"),
            std::string::npos);
}

TEST(SpecJsonErrors, ModelRanges) {
  EXPECT_EQ(error_of(json::parse(R"({"model": {"phi": 0.95}})")),
            "spec: model.phi: out of range (got 0.95; allowed: 0 < phi < 0.9)");
  EXPECT_NE(error_of(json::parse(R"({"model": {"phi": 0}})")).find("model.phi: out of range"),
            std::string::npos);
  EXPECT_EQ(error_of(json::parse(R"({"model": {"epsilon": 0}})")),
            "spec: model.epsilon: out of range (got 0; allowed: 0 < epsilon <= 1)");
  EXPECT_NE(error_of(json::parse(R"({"model": {"epsilon": 1.5}})")).find("model.epsilon"),
            std::string::npos);
  EXPECT_NO_THROW(spec_from_json(json::parse(R"({"model": {"epsilon": 1}})")));
  EXPECT_EQ(error_of(json::parse(R"({"model": {"exponent": 1}})")),
            "spec: model.exponent: out of range (got 1; allowed: 0.5 or 1.5)");
  EXPECT_NO_THROW(spec_from_json(json::parse(R"({"model": {"exponent": 1.5}})")));
  EXPECT_NE(error_of(json::parse(R"({"model": {"radius_ratio": 0.9}})"))
                .find("model.radius_ratio: out of range"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"model": {"C": -1}})")).find("model.C: out of range"),
            std::string::npos);
}

TEST(SpecJsonErrors, BoxTooSmall) {
  // Default cutoff: 2 * 1.4/2.4 + 0.01 + 0.3 = 1.4767, so L must be >= 4.43.
  const std::string e = error_of(json::parse(R"({"model": {"L": 4}})"));
  EXPECT_NE(e.find("spec: model.L: L too small for the neighbour cutoff (got 4;"),
            std::string::npos)
      << e;
  EXPECT_NO_THROW(spec_from_json(json::parse(R"({"model": {"L": 4.5}})")));
  // A larger skin moves the bound.
  EXPECT_NE(error_of(json::parse(R"({"model": {"L": 4.5}, "numerics": {"skin": 0.5}})"))
                .find("L too small for the neighbour cutoff"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"model": {"L": -1}})")).find("model.L: out of range"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"output": {"bin_width": 10}})"))
                .find("spec: output.bin_width: too wide for the box"),
            std::string::npos);
}

TEST(SpecJsonErrors, NumericsRanges) {
  EXPECT_EQ(error_of(json::parse(R"({"numerics": {"integrator": "rk4"}})")),
            "spec: numerics.integrator: unknown value (got \"rk4\"; allowed: verlet, gear5)");
  expect_refused(R"({"numerics": {"dt": 0.1}})", "numerics.dt: out of");
  expect_refused(R"({"numerics": {"dt": -0.001}})", "numerics.dt");
  expect_refused(R"({"numerics": {"skin": 0}})", "numerics.skin");
  expect_refused(R"({"guards": {"max_overlap": 0}})", "guards.max_overl");
  expect_refused(R"({"numerics": {"threads": 0}})", "numerics.threads");
  expect_refused(R"({"numerics": {"threads": 2.0}})", "numerics.threads: must be an integer");
  expect_refused(R"({"numerics": {"threads": 300}})", "numerics.threads: out of range");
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

TEST(SpecJsonErrors, Seed) {
  EXPECT_EQ(error_of(json::parse(R"({"preparation": {"seed": 1.5}})")),
            "spec: preparation.seed: must be an integer (got 1.5; allowed: integer >= 0)");
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"seed": 2.0}})"))
                .find("preparation.seed: must be an integer"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"seed": "7"}})"))
                .find("preparation.seed: wrong type"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"seed": -1}})"))
                .find("preparation.seed: out of range (got -1"),
            std::string::npos);
  EXPECT_EQ(spec_from_json(json::parse(R"({"preparation": {"seed": 0}})")).preparation.seed, 0u);
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"snapshot_frame": -2}})"))
                .find("preparation.snapshot_frame: out of range"),
            std::string::npos);
}

TEST(SpecJsonErrors, Protocol) {
  EXPECT_EQ(error_of(json::parse(R"({"preparation": {"protocol": "III"}})")),
            "spec: preparation.protocol: unknown value (got \"III\"; allowed: I, II, snapshot)");
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"protocol": "snapshot"}})"))
                .find("spec: preparation.snapshot_file: missing"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"protocol": "snapshot",
      "snapshot_file": ""}})"))
                .find("preparation.snapshot_file"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"snapshot_file": "a/run.h5"}})"))
                .find("preparation.snapshot_file: only allowed with protocol \"snapshot\""),
            std::string::npos);
  const RunSpec s = spec_from_json(
      json::parse(R"({"preparation": {"protocol": "snapshot", "snapshot_file": "a/run.h5"}})"));
  EXPECT_EQ(s.preparation.snapshot_file, "a/run.h5");
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"velocity_noise": 0.001}})"))
                .find("preparation.velocity_noise: only allowed with protocol \"snapshot\""),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"protocol": "snapshot",
      "snapshot_file": "a/run.h5", "velocity_noise": -1}})"))
                .find("preparation.velocity_noise"),
            std::string::npos);
  // velocity_noise is part of a snapshot start's canonical form only: specs of the other
  // protocols hash as they did before the field existed (the golden default hash holds).
  EXPECT_FALSE(spec_to_json(RunSpec{})["preparation"].contains("velocity_noise"));
  EXPECT_TRUE(spec_to_json(s)["preparation"].contains("velocity_noise"));
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"initial_scale": 1.1}})"))
                .find("preparation.initial_scale"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"preparation": {"temper_time": -1}})"))
                .find("preparation.temper_time"),
            std::string::npos);
}

TEST(SpecJsonErrors, RampStep) {
  EXPECT_EQ(error_of(json::parse(R"({"forcing": {"step": 0.02}})")),
            "spec: forcing.step: out of range (got 0.02; allowed: 0 < step <= |start - stop| = "
            "0.016)");
  EXPECT_NO_THROW(spec_from_json(json::parse(R"({"forcing": {"step": 0.016}})")));
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"schedule": [{"step": 0}]}})"))
                .find("spec: forcing.schedule[0].step: out of range"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"schedule": [{}, {"start": 0.01,
      "stop": 0.01}]}})"))
                .find("spec: forcing.schedule[1].stop: must differ from start"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"hold": 0}})")).find("forcing.hold: out of"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"stop": -0.1}})")).find("forcing.stop: out of"),
            std::string::npos);
}

TEST(SpecJsonErrors, OtherStagesAndForcing) {
  // A fixed stage and a quench have no valid default duration: it must be given.
  EXPECT_EQ(error_of(json::parse(R"({"forcing": {"schedule": "fixed", "F_e": 0.01}})")),
            "spec: forcing.duration: missing (allowed: number > 0)");
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"schedule": [{"schedule": "quench",
      "duration": 10, "drag": 0}]}})"))
                .find("forcing.schedule[0].drag: out of range"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"schedule": "fixed", "duration": 10,
      "F_e": -1}})"))
                .find("forcing.F_e: out of range"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"schedule": "sine"}})"))
                .find("forcing.schedule: unknown value (got \"sine\"; allowed: fixed, ramp, "
                      "quench)"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"schedule": []}})"))
                .find("spec: forcing.schedule: empty"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"forcing": {"arrest_dvy": 0}})")).find("forcing.arrest_dvy"),
            std::string::npos);
}

TEST(SpecJsonErrors, OutputCheckpointVersion) {
  EXPECT_NE(error_of(json::parse(R"({"output": {"sample_every": 2}})"))
                .find("spec: output.sample_every: out of range (got 2; allowed: 0 < "
                      "sample_every <= series_every = 1)"),
            std::string::npos);
  EXPECT_NE(
      error_of(json::parse(R"({"output": {"snapshot_every": -1}})")).find("output.snapshot_every"),
      std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"checkpoint": {"every_seconds": 0}})"))
                .find("checkpoint.every_seconds: out of range"),
            std::string::npos);
  EXPECT_EQ(error_of(json::parse(R"({"spec_version": 3})")),
            "spec: spec_version: unsupported spec version (got 3; allowed: 2)");
  EXPECT_NE(error_of(json::parse(R"({"spec_version": 1.0})")).find("must be an integer"),
            std::string::npos);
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
