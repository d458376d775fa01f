// The references generated from the code (scripts/reference_pages.py: the run spec's JSON
// Schema from `wetsim spec --schema`, its key reference, both tools' commands and options from
// their --help) must be what is committed under docs/reference/, so that they cannot go stale;
// the schema's defaults must be the canonical spec's; every spec under specs/ must name the
// schema and validate against it, and a broken spec must be refused by field.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "shell.h"
#include "temp_dir.h"
#include "tiny_study.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::sh;

const fs::path kSource = fs::path(TEST_SOURCE_DIR).parent_path();

using wetsim::testing::read_file;

json spec_schema() {
  const auto o = sh(std::string(WETSIM_EXE) + " spec --schema");
  EXPECT_EQ(o.rc, 0) << o.output;
  return json::parse(o.output);
}

TEST(ReferencePages, CommittedPagesAreWhatTheCodeGenerates) {
  const std::string dir = wetsim::testing::fresh_test_dir("reference", "pages");
  const auto o = sh("/usr/bin/python3 " + (kSource / "scripts/reference_pages.py").string() + " " +
                    WETGRANULAR_BUILD_DIR + " " + dir);
  ASSERT_EQ(o.rc, 0) << o.output;
  int pages = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++pages;
    const fs::path committed = kSource / "docs/reference" / e.path().filename();
    ASSERT_TRUE(fs::exists(committed)) << committed << " is not committed";
    EXPECT_EQ(read_file(e.path()), read_file(committed))
        << committed << " differs from what the code generates: run "
        << "scripts/reference_pages.py build docs/reference and commit the result";
  }
  EXPECT_EQ(pages, 11);
}

// No hand-written page states a current format version other than the code's (versions.md,
// generated and checked above): "store schema N", "checkpoint format N" and "spec version N
// (`kSpecVersion`" anywhere under docs/ and studies/ must name today's N.
TEST(ReferencePages, HandWrittenPagesStateTheCodesVersions) {
  const std::string v = read_file(kSource / "docs/reference/versions.md");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(v, m, std::regex(R"(\| run spec \| (\d+) \|)")));
  const std::string spec = m[1];
  ASSERT_TRUE(std::regex_search(v, m, std::regex(R"(\| checkpoint \| (\d+) )")));
  const std::string checkpoint = m[1];
  ASSERT_TRUE(std::regex_search(v, m, std::regex(R"(\| store schema \| (\d+) \|)")));
  const std::string schema = m[1];
  ASSERT_TRUE(std::regex_search(v, m, std::regex(R"(\| result.json \| (\d+) \|)")));
  const std::string result = m[1];
  const std::vector<std::pair<std::regex, std::string>> claims = {
      {std::regex(R"(store schema (\d+))"), schema},
      {std::regex(R"(schema version (?:is )?\**(\d+))"), schema},
      {std::regex(R"(result\.json format (\d+))"), result},
      {std::regex(R"(checkpoint format (\d+))"), checkpoint},
      {std::regex(R"(spec version (\d+) \(`kSpecVersion`)"), spec}};
  int pages = 0;
  for (const fs::path& root : {kSource / "docs", kSource / "studies", kSource / "README.md"}) {
    std::vector<fs::path> files;
    if (fs::is_regular_file(root)) {
      files.push_back(root);
    } else {
      for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (e.path().extension() == ".md" && e.path().parent_path().filename() != "reference") {
          files.push_back(e.path());
        }
      }
    }
    for (const fs::path& f : files) {
      ++pages;
      const std::string text = read_file(f);
      for (const auto& [re, current] : claims) {
        for (auto it = std::sregex_iterator(text.begin(), text.end(), re);
             it != std::sregex_iterator(); ++it) {
          EXPECT_EQ((*it)[1].str(), current) << f << ": \"" << (*it)[0].str() << "\"";
        }
      }
    }
  }
  EXPECT_GT(pages, 10);
}

// Every default in the schema is the value the canonical spec of {} holds: the schema walks the
// same descriptions as the writer, and this checks it.
TEST(ReferencePages, SchemaDefaultsAreTheCanonicalSpecs) {
  const std::string dir = wetsim::testing::fresh_test_dir("reference", "defaults");
  std::ofstream(dir + "/empty.json") << "{}";
  const auto o = sh(std::string(WETSIM_EXE) + " spec " + dir + "/empty.json");
  ASSERT_EQ(o.rc, 0) << o.output;
  const json canonical = json::parse(o.output.substr(0, o.output.rfind("\nhash ")));
  const json schema = spec_schema();
  int compared = 0;
  for (const auto& [section, value] : canonical.items()) {
    if (section == "spec_version") {
      EXPECT_EQ(schema["properties"]["spec_version"]["const"], value);
      continue;
    }
    if (section == "forcing") continue;  // a stage list; its kinds are compared below
    const json& props = schema["properties"][section]["properties"];
    for (const auto& [key, v] : value.items()) {
      ASSERT_TRUE(props.contains(key)) << section << "." << key << " missing from the schema";
      if (!props[key].contains("default")) {  // resolved from other fields (bridge_events)
        EXPECT_NE(props[key]["description"].get<std::string>().find("Default:"), std::string::npos)
            << section << "." << key;
        continue;
      }
      EXPECT_EQ(props[key]["default"], v) << section << "." << key;
      ++compared;
    }
  }
  const json& ramp =
      schema["properties"]["forcing"]["oneOf"][0]["properties"]["schedule"]["items"]["oneOf"][1];
  ASSERT_EQ(ramp["properties"]["schedule"]["const"], "ramp");
  for (const auto& [key, v] : canonical["forcing"]["schedule"][0].items()) {
    EXPECT_EQ(ramp["properties"][key]["default"], v) << "ramp stage " << key;
    ++compared;
  }
  EXPECT_GT(compared, 30);
}

// jsonschema (Debian's python3-jsonschema) judges the files; the schema is the one the code
// prints now, its $refs resolved beside it (the study's "base" refers to run_spec.schema.json).
std::string validate(const std::string& schema_file, const std::string& file) {
  // check_schema comes last: called first, this jsonschema (4.10) no longer resolves the
  // relative $ref of the study's "base".
  const auto o =
      sh("/usr/bin/python3 -c 'import json, sys, pathlib\n"
         "from jsonschema import Draft202012Validator as V, RefResolver\n"
         "p = pathlib.Path(sys.argv[1]).resolve(); s = json.load(open(p))\n"
         "v = V(s, resolver=RefResolver(base_uri=p.as_uri(), referrer=s))\n"
         "for e in sorted(v.iter_errors(json.load(open(sys.argv[2]))), key=str):\n"
         "    print(\"/\".join(map(str, e.absolute_path)) + \": \" + e.message)\n"
         "V.check_schema(s)\n' " +
         schema_file + " " + file);
  EXPECT_EQ(o.rc, 0) << "python3-jsonschema missing? (scripts/setup.sh installs it)\n" << o.output;
  return o.output;
}

TEST(ReferencePages, EverySpecNamesAndValidatesAgainstTheSchema) {
  const std::string dir = wetsim::testing::fresh_test_dir("reference", "validate");
  const std::string schema = dir + "/run_spec.schema.json";
  std::ofstream(schema) << spec_schema().dump(2);
  int specs = 0;
  for (const auto& e : fs::directory_iterator(kSource / "specs")) {
    if (e.path().extension() != ".json") continue;
    ++specs;
    const json j = json::parse(read_file(e.path()));
    EXPECT_EQ(j.value("$schema", ""), "../docs/reference/run_spec.schema.json") << e.path();
    EXPECT_EQ(validate(schema, e.path().string()), "") << e.path();
    // and wetsim takes the $schema key as a pointer, not as part of the spec: the same run id
    json without = j;
    without.erase("$schema");
    std::ofstream(dir + "/without.json") << without.dump();
    const auto with_key = sh(std::string(WETSIM_EXE) + " spec " + e.path().string());
    const auto without_key = sh(std::string(WETSIM_EXE) + " spec " + dir + "/without.json");
    ASSERT_EQ(with_key.rc, 0) << with_key.output;
    EXPECT_EQ(with_key.output, without_key.output) << e.path();
  }
  EXPECT_GT(specs, 0);
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"model": {"phi": 0.95}})", "model/phi: 0.95 is greater than or equal to"},
           {R"({"model": {"duraton": 1}})", "'duraton' was unexpected"},
           {R"({"numerics": {"integrator": "rk4"}})", "numerics/integrator: 'rk4' is not one of"},
           {R"({"model": {"exponent": 1.0}})", "model/exponent: 1.0 is not one of"},
           {R"({"forcing": {"schedule": [{"schedule": "fixed", "F_e": 0.01}]}})", "forcing: "}}) {
    std::ofstream(dir + "/bad.json") << text;
    EXPECT_NE(validate(schema, dir + "/bad.json").find(field), std::string::npos) << text;
  }
}

TEST(ReferencePages, EveryStudyNamesAndValidatesAgainstTheSchema) {
  const std::string dir = wetsim::testing::fresh_test_dir("reference", "studies");
  std::ofstream(dir + "/run_spec.schema.json") << spec_schema().dump(2);
  const auto printed = sh(std::string(WETSWEEP_EXE) + " schema");
  ASSERT_EQ(printed.rc, 0) << printed.output;
  const std::string schema = dir + "/study.schema.json";
  std::ofstream(schema) << printed.output;
  int studies = 0;
  for (const auto& e : fs::recursive_directory_iterator(kSource / "studies")) {
    if (e.path().extension() != ".json") continue;
    ++studies;
    const json j = json::parse(read_file(e.path()));
    const fs::path expected =
        fs::relative(kSource / "docs/reference/study.schema.json", e.path().parent_path());
    EXPECT_EQ(j.value("$schema", ""), expected.string()) << e.path();
    EXPECT_EQ(validate(schema, e.path().string()), "") << e.path();
  }
  EXPECT_GT(studies, 20);
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"name": "x", "measurement": "F_s_bisection"})", "'bisection' is a required"},
           {R"({"name": "x", "measurment": "F_s"})", "'measurment' was unexpected"},
           {R"({"name": "x", "axes": {"model.phi": []}})", "axes/model.phi: [] is not valid"},
           {R"({"name": "x", "slurm": {"time": "soon"}})", "slurm/time: 'soon' does not match"},
           {R"({"name": "x", "measurement": "F_s_design",
                "bisection": {"low": 1, "high": 2, "tolerance": 0.1}})",
            "'tolerance' was unexpected"},
           {R"({"name": "x", "base": {"model": {"phi": 0.95}}})", "base/model/phi: 0.95"},
           {R"({"name": "x", "figures": ["fig9"]})", "figures/0: 'fig9' is not one of"}}) {
    std::ofstream(dir + "/bad.json") << text;
    EXPECT_NE(validate(schema, dir + "/bad.json").find(field), std::string::npos) << text;
  }
  // wetsweep reads $schema as a pointer and refuses one that is not a string, by name.
  std::ofstream(dir + "/bad.json") << R"({"$schema": 3, "name": "x"})";
  const auto bad = sh(std::string(WETSWEEP_EXE) + " --db " + dir + "/s.sqlite launch " + dir +
                      "/bad.json --dry-run 1e7");
  EXPECT_EQ(bad.rc, 2) << bad.output;
  EXPECT_NE(bad.output.find("$schema: wrong type"), std::string::npos) << bad.output;
  // Both schemas to a full disk: an I/O error, exit 4, not a silent success (the subshell keeps
  // stderr on the pipe while stdout goes to /dev/full).
  const auto full_study = sh("(" + std::string(WETSWEEP_EXE) + " schema > /dev/full)");
  EXPECT_EQ(full_study.rc, 4) << full_study.output;
  EXPECT_NE(full_study.output.find("No space left on device"), std::string::npos)
      << full_study.output;
  const auto full_spec = sh("(" + std::string(WETSIM_EXE) + " spec --schema > /dev/full)");
  EXPECT_EQ(full_spec.rc, 4) << full_spec.output;
  EXPECT_NE(full_spec.output.find("No space left on device"), std::string::npos)
      << full_spec.output;
  const auto demo =
      sh(std::string(WETSWEEP_EXE) + " --db " + dir + "/s.sqlite --wetsim " + WETSIM_EXE +
         " launch " + (kSource / "studies/demo.json").string() + " --dry-run 1e7");
  EXPECT_EQ(demo.rc, 0) << demo.output;
}

// The guide's complete spec (docs/running_one_simulation.md, "The run specification") names
// every key the schema has in every section of fixed keys (the forcing's forms are listed
// after it), and is the defaults: as a spec it has the run id of an empty one.
TEST(ReferencePages, TheGuidesCompleteSpecIsEveryKeyAtItsDefault) {
  const std::string guide = read_file((kSource / "docs/running_one_simulation.md").string());
  const auto at = guide.find("### The run specification");
  ASSERT_NE(at, std::string::npos);
  const auto open = guide.find("```json\n", at), close = guide.find("```\n", open + 8);
  ASSERT_NE(open, std::string::npos);
  const json block = json::parse(guide.substr(open + 8, close - open - 8), nullptr, false);
  ASSERT_TRUE(block.is_object()) << "the guide's spec block is not JSON";
  const json schema = spec_schema();
  for (const auto& [section, sub] : schema["properties"].items()) {
    if (!sub.is_object() || !sub.contains("properties") || sub["properties"].empty()) continue;
    ASSERT_TRUE(block.contains(section)) << section;
    std::vector<std::string> want, have;
    for (const auto& [k, v] : sub["properties"].items()) want.push_back(k);
    for (const auto& [k, v] : block[section].items()) have.push_back(k);
    std::sort(want.begin(), want.end());
    std::sort(have.begin(), have.end());
    EXPECT_EQ(have, want) << "the guide's \"" << section << "\" against the schema";
  }
  const std::string dir = wetsim::testing::fresh_test_dir("reference", "guide_spec");
  std::ofstream(dir + "/guide.json") << block.dump();
  std::ofstream(dir + "/empty.json") << "{}";
  const auto hash = [&](const std::string& file) {
    const auto o = sh(std::string(WETSIM_EXE) + " spec " + dir + "/" + file);
    EXPECT_EQ(o.rc, 0) << o.output;
    std::smatch m;
    return std::regex_search(o.output, m, std::regex("\nhash ([0-9a-f]{16})")) ? m.str(1) : "";
  };
  EXPECT_EQ(hash("guide.json"), hash("empty.json"));
  EXPECT_FALSE(hash("empty.json").empty());
}

}  // namespace
