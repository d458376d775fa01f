// Run specifications refused: unknown keys, wrong types, values out of range, relations
// between sections; each message names the JSON path, the value and what is allowed.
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

// ---- Error messages ----

TEST(SpecJsonErrors, UnknownKeys) {
  EXPECT_EQ(error_of(json::parse(R"({"modle": {}})")),
            "spec: modle: unknown key; did you mean model? (allowed: spec_version, model, numerics, guards, "
            "preparation, forcing, output, checkpoint, $schema)");
  EXPECT_EQ(error_of(json::parse(R"({"$schema": 3})")),
            "spec: $schema: wrong type (got 3; allowed: a string (the schema's path or URI))");
  EXPECT_EQ(error_of(json::parse(R"({"numerics": {"skni": 0.3}})")),
            "spec: numerics.skni: unknown key; did you mean skin? (allowed: integrator, dt, skin, check_neighbours, "
            "threads, bridge_events, pair_kernel)");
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
  expect_refused(R"({"numerics": {"pair_kernel": "simd"}})", "numerics.pair_kernel");
  expect_refused(R"({"numerics": {"threads": 2.0}})", "numerics.threads: must be an integer");
  expect_refused(R"({"numerics": {"threads": 300}})", "numerics.threads: out of range");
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
  EXPECT_EQ(error_of(json::parse(R"({"spec_version": 4})")),
            "spec: spec_version: unsupported spec version (got 4; allowed: 3)");
  EXPECT_NE(error_of(json::parse(R"({"spec_version": 2})")).find("numerics.bridge_events"),
            std::string::npos);
  // Exact placement is verlet's; gear5 must say "step" or leave it out (its own default).
  EXPECT_NE(error_of(json::parse(R"({"numerics": {"integrator": "gear5", "bridge_events":
      "exact"}})"))
                .find("spec: numerics.bridge_events: exact bridge events are built for verlet"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"numerics": {"bridge_events": "late"}})"))
                .find("numerics.bridge_events"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"spec_version": 1.0})")).find("must be an integer"),
            std::string::npos);
}

}  // namespace
}  // namespace wetsim
