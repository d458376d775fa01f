// Study definitions: expansion over axes (product) and zipped groups, run identity by
// content (golden ids), and bad studies rejected with the JSON path and the reason.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "study/spec_oracle.h"
#include "study/study.h"
#include "temp_dir.h"

namespace wetsweep {
namespace {

using nlohmann::json;

json small_study() {
  return json::parse(R"({
    "name": "t",
    "measurement": "F_s",
    "base": {"model": {"L": 12}, "preparation": {"inflation_time": 5},
             "forcing": {"schedule": "ramp", "start": 0.04, "stop": 0.02, "step": 0.01,
                         "hold": 4, "initial_hold": 4}},
    "axes": {"model.phi": [0.68, 0.72], "preparation.seed": {"from": 1, "to": 3}},
    "zip": [{"model.epsilon": [0.01, 0.02], "forcing.hold": [4, 6]}]
  })");
}

std::string error_of(const json& j) {
  try {
    plan_runs(study_from_json(j, "bad.json"), WETSIM_EXE);
  } catch (const StudyError& e) {
    return e.what();
  }
  return "";
}

TEST(Study, ProductOfAxesAndZippedGroups) {
  const Study s = study_from_json(small_study(), "t.json");
  const auto runs = expand(s);
  ASSERT_EQ(runs.size(), 2u * 3u * 2u);
  std::set<std::string> points, specs;
  for (const auto& r : runs) {
    points.insert(r.point.dump());
    specs.insert(r.spec.dump());
    EXPECT_FALSE(r.point.contains("preparation.seed"));  // the seed is not a state point
    // Zipped values go together.
    const double eps = r.spec["model"]["epsilon"], hold = r.spec["forcing"]["hold"];
    EXPECT_EQ(hold, eps == 0.01 ? 4.0 : 6.0);
    EXPECT_EQ(r.spec["model"]["L"], 12);  // the base stays
  }
  EXPECT_EQ(points.size(), 4u);
  EXPECT_EQ(specs.size(), 12u);
  // The last factor (the zipped group) runs fastest, then the seed, then phi.
  EXPECT_EQ(runs[0].spec["preparation"]["seed"], 1);
  EXPECT_EQ(runs[2].spec["preparation"]["seed"], 2);
  EXPECT_EQ(runs[4].spec["preparation"]["seed"], 3);
  EXPECT_EQ(runs[6].spec["model"]["phi"], 0.72);
}

TEST(Study, RangesAreInclusive) {
  json j = small_study();
  j["axes"] = {{"model.phi", {{"from", 0.6}, {"to", 0.7}, {"step", 0.05}}}};
  j.erase("zip");
  const auto runs = expand(study_from_json(j, "t.json"));
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_DOUBLE_EQ(runs[2].spec["model"]["phi"].get<double>(), 0.7);
}

// Ids are hashes of the canonical spec: these must not change unless the spec format does
// (then bump kSpecVersion in sim/run_spec.h, and every id changes on purpose).
TEST(Study, GoldenRunIds) {
  json j = small_study();
  j["axes"] = {{"model.phi", {0.68, 0.72}}};
  j.erase("zip");
  const auto runs = plan_runs(study_from_json(j, "t.json"), WETSIM_EXE);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].run_id, "28fda3a9cd3ec3e6");  // spec version 3 (issue 13)
  EXPECT_EQ(runs[1].run_id, "6a03ba2817490601");
  EXPECT_EQ(runs[0].n_disks, 122);
  EXPECT_GT(runs[0].cost, 0);
}

TEST(Study, SameContentSameIdsAndNewAxisValueAddsOnlyNewRuns) {
  const auto a = plan_runs(study_from_json(small_study(), "t.json"), WETSIM_EXE);
  json j = small_study();
  j["axes"]["model.phi"] = {0.68, 0.72, 0.76};
  j["base"]["model"]["L"] = 12.0;  // 12 and 12.0 are the same spec
  const auto b = plan_runs(study_from_json(j, "t.json"), WETSIM_EXE);
  std::set<std::string> ia, ib;
  for (const auto& r : a) ia.insert(r.run_id);
  for (const auto& r : b) ib.insert(r.run_id);
  EXPECT_EQ(ia.size(), 12u);
  EXPECT_EQ(ib.size(), 18u);
  for (const auto& id : ia) EXPECT_TRUE(ib.count(id)) << id;
}

TEST(Study, BadStudiesNameTheFieldAndTheReason) {
  auto expect = [](json j, const std::string& needle) {
    const std::string e = error_of(j);
    EXPECT_NE(e.find(needle), std::string::npos) << "wanted '" << needle << "' in: " << e;
    EXPECT_NE(e.find("bad.json"), std::string::npos) << e;
  };
  json j = small_study();
  j["axis"] = json::object();
  expect(j, "axis: unknown key");
  j = small_study();
  j["axes"]["model.phi"] = "0.7";
  expect(j, "axes.model.phi: wrong type");
  j = small_study();
  j["axes"]["model.phi"] = json::array();
  expect(j, "axes.model.phi: empty axis");
  j = small_study();
  // Values of spec fields are wetsim's to judge (spec_oracle.h); its verdict is reported at
  // the axis entry that gave the value.
  j["axes"]["model.phi"] = {0.7, 0.95};
  expect(j, "axes.model.phi[1]: out of range (got 0.95; allowed: 0 < phi < 0.9)");
  j["axes"]["model.phi"] = {0.0};
  expect(j, "axes.model.phi[0]: out of range (got 0.0; allowed: 0 < phi < 0.9)");
  j = small_study();
  j["zip"][0]["model.epsilon"] = {0.01, -0.01};
  expect(j, "zip[0].model.epsilon[1]: out of range (got -0.01; allowed: 0 < epsilon <= 1)");
  j = small_study();
  j["axes"]["preparation.seed"] = {1, 2.5};
  expect(j, "axes.preparation.seed[1]: must be an integer (got 2.5; allowed: integer >= 0)");
  j["axes"]["preparation.seed"] = {-1};
  expect(j, "axes.preparation.seed[0]: out of range (got -1; allowed: integer >= 0)");
  j = small_study();
  j["base"]["model"]["L"] = 3;
  expect(j, "base.model.L: ");
  j = small_study();
  j["axes"]["model.L"] = {12, 3};
  expect(j, "axes.model.L[1]: ");
  j = small_study();
  j["base"]["model"]["phii"] = 0.7;
  expect(j, "base.model.phii: unknown key");
  j = small_study();
  j["zip"][0]["forcing.hold"] = {4};  // one value beside epsilon's two (keys in sorted order)
  expect(j,
         "zip[0].model.epsilon: 2 values, but zip[0].forcing.hold has 1: zipped axes go together");
  j = small_study();
  j.erase("zip");
  j["base"]["forcing"] = {{"schedule", "fixed"}, {"F_e", 0.01}, {"duration", 10}};
  expect(j, "needs a ramp down");
}

// What the fuzz test (test_study_fuzz.cpp) found, each a crash or a foreign exception before:
// a range too long for any integer (the count overflowed, the axis came out empty and expand
// read past it), an axis that is no spec path (an empty part), and a product of axes far
// beyond any study (it was expanded whole).
TEST(Study, HugeRangesBadPathsAndRunawayProductsAreRefusedByName) {
  auto expect = [](json j, const std::string& needle) {
    try {
      const Study s = study_from_json(j, "bad.json");
      (void)expand(s);
      ADD_FAILURE() << "accepted; wanted '" << needle << "'";
    } catch (const StudyError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "wanted '" << needle << "' in: " << e.what();
    }
  };
  json j = small_study();
  j["axes"]["model.phi"] = {{"from", 0}, {"to", 1e308}};
  expect(j, "axes.model.phi: more than 100000 values");
  j["axes"]["model.phi"] = {{"from", -1e308}, {"to", 1e308}, {"step", 1e-308}};
  expect(j, "axes.model.phi: more than 100000 values");
  j["axes"]["model.phi"] = {{"from", "a"}, {"to", "b"}};
  expect(j, "axes.model.phi.from: wrong type (got \"a\"; allowed: number)");
  j = small_study();
  j["axes"].erase("model.phi");
  j["axes"]["model..phi"] = {0.7};
  expect(j, "axes.model..phi: 'model..phi' is not a spec field");
  j = small_study();
  j["axes"][""] = {0.7};
  expect(j, "is not a spec field");
  j = small_study();
  j["axes"]["model.phi"] = {{"from", 1}, {"to", 2000}};
  j["axes"]["preparation.inflation_time"] = {{"from", 1}, {"to", 2000}};
  expect(j, "axes: 2.4e+07 runs in all, more than 1000000 (split the study)");
}

// An empty file (or one of white space) is named as such, not by the JSON parser's own text.
TEST(Study, EmptyFileIsNamedAsEmpty) {
  const std::string file = wetsim::testing::fresh_test_dir("study_empty", "x") + "/empty.json";
  std::ofstream(file) << " \n";
  try {
    (void)read_study(file);
    ADD_FAILURE() << "accepted";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("study " + file + ": the file is empty"), std::string::npos)
        << e.what();
  }
}

TEST(Study, NestingBeyondTheLimitIsRefusedBeforeParsing) {
  const std::string file = wetsim::testing::fresh_test_dir("study_deep", "x") + "/deep.json";
  std::ofstream(file) << R"({"name": "deep", "base": {"a": )" << std::string(100000, '[') << "1"
                      << std::string(100000, ']') << "}}";
  try {
    (void)read_study(file);
    ADD_FAILURE() << "accepted";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("study " + file +
                                         ": nests arrays and objects more than 64 deep"),
              std::string::npos)
        << e.what();
  }
}

// Spec version 1's whole-system arrest threshold in a study: wetsim, the one judge of a spec,
// refuses it, and the message names the study's field and the new key.
TEST(Study, OldArrestKeyIsRefusedNamingTheNewOne) {
  const json study = {
      {"name", "old"},
      {"measurement", "fixed"},
      {"base",
       {{"forcing",
         {{"schedule", "fixed"}, {"F_e", 0.01}, {"duration", 10}, {"arrest_rupture_rate", 1.0}}}}},
      {"axes", {{"preparation.seed", {1}}}}};
  const std::string m = error_of(study);  // as `wetsweep launch` checks a study
  EXPECT_NE(m.find("base.forcing.arrest_rupture_rate"), std::string::npos) << m;
  EXPECT_NE(m.find("arrest_rupture_rate_per_disk"), std::string::npos) << m;
}

// The "slurm" block: each value as it will stand on an #SBATCH line, or a refusal that names
// the key; nothing that could break the line or add an option gets in.
TEST(Study, SlurmBlockIsReadAndEveryBadValueNamed) {
  json j = small_study();
  j["slurm"] = {{"partition", "long"},
                {"account", "phys-42"},
                {"qos", "normal"},
                {"time", "2-00:00:00"},
                {"memory", "4G"},
                {"signal_seconds", 600},
                {"extra", {"--exclusive", "--constraint=avx2"}}};
  const Study s = study_from_json(j, "t.json");
  EXPECT_EQ(s.slurm.partition, "long");
  EXPECT_EQ(s.slurm.account, "phys-42");
  EXPECT_EQ(s.slurm.qos, "normal");
  EXPECT_EQ(s.slurm.time_limit, "2-00:00:00");
  EXPECT_EQ(s.slurm.memory, "4G");
  EXPECT_EQ(s.slurm.signal_seconds, 600);
  EXPECT_EQ(s.slurm.extra, (std::vector<std::string>{"--exclusive", "--constraint=avx2"}));
  EXPECT_EQ(study_from_json(small_study(), "t.json").slurm.time_limit, "1-00:00:00");  // default
  auto refusal = [&](const std::string& key, const json& value) {
    json bad = small_study();
    bad["slurm"] = {{key, value}};
    try {
      study_from_json(bad, "t.json");
    } catch (const StudyError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("partition", "long\n#SBATCH --x").find("slurm.partition"), std::string::npos);
  EXPECT_NE(refusal("time", "soon").find("slurm.time"), std::string::npos);
  EXPECT_NE(refusal("time", "0").find("slurm.time"), std::string::npos);
  EXPECT_NE(refusal("memory", "lots").find("slurm.memory"), std::string::npos);
  EXPECT_NE(refusal("signal_seconds", 5).find("slurm.signal_seconds"), std::string::npos);
  EXPECT_NE(refusal("signal_seconds", 100000).find("slurm.signal_seconds"), std::string::npos);
  EXPECT_NE(refusal("extra", json::array({"--ok", "--a b"})).find("slurm.extra[1]"),
            std::string::npos);
  EXPECT_NE(refusal("extra", json::array({"-x"})).find("slurm.extra[0]"), std::string::npos);
  EXPECT_NE(refusal("partitoin", "x").find("slurm.partitoin: unknown key"), std::string::npos);
  // Packing: cpus required, each number in its range, late_runs one of two words.
  EXPECT_NE(refusal("pack", {{"nodes", 2}}).find("slurm.pack.cpus: required"), std::string::npos);
  EXPECT_NE(refusal("pack", {{"cpus", 0}}).find("slurm.pack.cpus: got 0"), std::string::npos);
  EXPECT_NE(refusal("pack", {{"cpus", 4}, {"nodes", 5000}}).find("slurm.pack.nodes"),
            std::string::npos);
  EXPECT_NE(refusal("pack", {{"cpus", 4}, {"late_runs", "now"}}).find("slurm.pack.late_runs"),
            std::string::npos);
  EXPECT_NE(refusal("pack", {{"cpu", 4}}).find("slurm.pack.cpu: unknown key"), std::string::npos);
  EXPECT_NE(refusal("pack", 4).find("slurm.pack: wrong type"), std::string::npos);
  json packed = small_study();
  packed["slurm"] = {{"pack", {{"cpus", 64}, {"nodes", 2}, {"late_runs", "start"}}}};
  const SlurmPack pack = study_from_json(packed, "t.json").slurm.pack;
  EXPECT_EQ(pack.cpus, 64);
  EXPECT_EQ(pack.nodes, 2);
  EXPECT_EQ(pack.allocations, 1);
  EXPECT_EQ(pack.idle_seconds, 60);
  EXPECT_TRUE(pack.start_late);
  EXPECT_EQ(study_from_json(small_study(), "t.json").slurm.pack.cpus, 0);  // no packing
  // The default warning (300 s) would not come inside a 3-minute allocation.
  EXPECT_NE(refusal("time", "3").find("slurm.signal_seconds: 300 s is not below"),
            std::string::npos);
  EXPECT_EQ(slurm_time_seconds("90"), 5400);
  EXPECT_EQ(slurm_time_seconds("1:30"), 90);
  EXPECT_EQ(slurm_time_seconds("1:00:00"), 3600);
  EXPECT_EQ(slurm_time_seconds("1-12"), 129600);
  EXPECT_EQ(slurm_time_seconds("1-00:01"), 86460);
  EXPECT_EQ(slurm_time_seconds("x"), -1);
  EXPECT_EQ(slurm_time_seconds("99999999999999999999"), -1);  // refused, not an overflow
  EXPECT_NE(refusal("time", "99999999999999999999").find("slurm.time"), std::string::npos);
}

}  // namespace
}  // namespace wetsweep
