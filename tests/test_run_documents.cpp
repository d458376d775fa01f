// The documents of the worker contract (contract/*_document.h, contract/spec_answer.h): what
// wetsim writes is what the readers read, member for member; result.json files of format 1,
// written by the wetsim of before (committed under tests/data/result_format1/), are still read,
// with a fixed run's "done" read as fluid; a document that lacks a member or holds the wrong
// type is refused with the member named; the schemas `wetsim formats` prints accept the files
// a real run writes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "contract/exit_codes.h"
#include "contract/progress_document.h"
#include "contract/result_checksum.h"
#include "contract/result_document.h"
#include "contract/run_folder_files.h"
#include "contract/spec_answer.h"
#include "shell.h"
#include "small_runs.h"
#include "spec/spec_json.h"

namespace wetcontract {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::sh;

const fs::path kOld = fs::path(TEST_SOURCE_DIR) / "data" / "result_format1";
const std::string kWetsim = WETSIM_EXE;

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

// The DocumentError's message, or "" if it read.
std::string refusal(const json& j) {
  try {
    read_result(j, "r.json");
    return "";
  } catch (const DocumentError& e) {
    return e.what();
  }
}

ResultDocument filled() {
  ResultDocument d;
  d.spec_hash = "0123456789abcdef";
  d.outcome = kOutcomeArrested;
  d.n_disks = 124;
  d.phi_actual = 0.7000000000000001;
  d.dt = 1e-3;
  d.integrator = "verlet";
  d.steps_taken = 123456789012ULL;
  d.performance = {12.5, 3.25e6, 17, 2};
  d.steps.push_back({0, "ramp_step", 0.02, 10, 14, 0.125, std::nullopt, 1e-3, 13.5, "arrested"});
  d.steps.push_back({1, "fixed", 0.01, 14, 20, std::nullopt, -0.5, 0, std::nullopt, "fluid"});
  d.critical.F_s = CriticalForce{0.015, 0.01, 0.02};
  d.max_overlap = 0.031;
  return d;
}

TEST(RunDocuments, ResultWrittenAndReadBackIsTheSameDocument) {
  const ResultDocument d = filled();
  json j = write_document(d);
  EXPECT_EQ(j["format"], kResultFormat);
  EXPECT_TRUE(j["steps"][0]["dvy_harmonic"].is_null());  // absent: null, not missing
  EXPECT_TRUE(j["critical"]["F_f"].is_null());
  j[kResultChecksumKey] = result_checksum(j);
  // Through text, as the driver reads it: every double to the same bits.
  const ResultDocument back = read_result(json::parse(j.dump(2)), "r.json");
  EXPECT_EQ(write_document(back), write_document(d));
  EXPECT_EQ(back.steps_taken, 123456789012ULL);
  EXPECT_EQ(back.phi_actual, 0.7000000000000001);
  ASSERT_TRUE(back.steps[0].arrest_time.has_value());
  EXPECT_EQ(*back.steps[0].arrest_time, 13.5);
  EXPECT_FALSE(back.steps[1].dvy.has_value());
  EXPECT_EQ(back.critical.F_s->high, 0.02);
}

TEST(RunDocuments, ReaderNamesTheMemberItRefuses) {
  json j = write_document(filled());
  json missing = j;
  missing.erase("n_disks");
  EXPECT_EQ(refusal(missing), "r.json.n_disks: missing");
  json wrong = j;
  wrong["steps"][1]["F_e"] = "0.01";
  EXPECT_EQ(refusal(wrong), "r.json.steps[1].F_e: not a number");
  json negative = j;
  negative["steps_taken"] = -1;
  EXPECT_EQ(refusal(negative), "r.json.steps_taken: not a non-negative integer");
  json outcome = j;
  outcome["outcome"] = "done";
  EXPECT_EQ(refusal(outcome), "r.json.outcome: \"done\" is not fluid, arrested or undetermined");
  json none = j;
  none["outcome"] = nullptr;
  EXPECT_EQ(refusal(none), "r.json.outcome: missing for a finished run");
  json status = j;
  status["status"] = "arrested";  // format 1's word, in a format-2 file
  EXPECT_EQ(refusal(status), "r.json.status: \"arrested\" is not done or failed");
  json newer = j;
  newer["format"] = kResultFormat + 1;
  EXPECT_NE(refusal(newer).find("r.json.format: 3 is not a format this build reads"),
            std::string::npos);
  EXPECT_EQ(refusal(json::array()), "r.json: not a JSON object");
  // A member the struct does not name (a newer writer's) is no reason to refuse.
  json extra = j;
  extra["something_new"] = 1;
  EXPECT_EQ(refusal(extra), "");
}

// The files were written by the wetsim of commit 721f6d8 (before result.json had a format):
// each still carries the checksum it was written with, so none was edited since.
TEST(RunDocuments, FormatOneFilesOfTheOldWetsimAreRead) {
  struct Case {
    const char* file;
    const char* status;
    const char* outcome;
  };
  for (const Case& c : {Case{"fixed_fluid.json", "done", "fluid"},
                        Case{"fixed_arrested.json", "done", "arrested"},
                        Case{"ramp.json", "done", "fluid"},
                        Case{"failed.json", "failed", nullptr}}) {
    SCOPED_TRACE(c.file);
    const json j = read_json(kOld / c.file);
    ASSERT_FALSE(j.contains("format"));
    EXPECT_EQ(result_checksum_problem(j), "");
    const ResultDocument d = read_result(j, c.file);
    EXPECT_EQ(d.format, 1);
    EXPECT_EQ(d.status, c.status);
    EXPECT_EQ(d.outcome.has_value(), c.outcome != nullptr);
    if (c.outcome) {
      EXPECT_EQ(*d.outcome, c.outcome);
    }
    EXPECT_EQ(d.spec_hash.size(), 16u);
    EXPECT_GT(d.n_disks, 0);
  }
  // What format 1 said in "status": "done" for the fluid fixed run, the verdict otherwise.
  EXPECT_EQ(read_json(kOld / "fixed_fluid.json")["status"], "done");
  EXPECT_EQ(read_json(kOld / "fixed_arrested.json")["status"], "arrested");
  const ResultDocument ramp = read_result(read_json(kOld / "ramp.json"), "ramp.json");
  ASSERT_TRUE(ramp.critical.F_s.has_value());
  EXPECT_LT(ramp.critical.F_s->low, ramp.critical.F_s->high);
  EXPECT_GT(ramp.steps.size(), 2u);
  const ResultDocument failed = read_result(read_json(kOld / "failed.json"), "failed.json");
  EXPECT_EQ(failed.exit_code, kExitUnstable);
  EXPECT_NE(failed.error->find("numerical instability"), std::string::npos);
  EXPECT_TRUE(failed.steps.empty());
}

std::string write_spec(const std::string& dir, const wetsim::RunSpec& s) {
  const std::string path = dir + "/spec_in.json";
  std::ofstream(path) << wetsim::spec_to_json(s).dump(2);
  return path;
}

// jsonschema (Debian's python3-jsonschema) judges the file against one of `wetsim formats`.
std::string schema_errors(const std::string& schemas, const std::string& name,
                          const std::string& file) {
  const auto o = sh(
      "/usr/bin/python3 -c 'import json, sys\n"
      "from jsonschema import Draft202012Validator as V\n"
      "s = json.load(open(sys.argv[1]))[sys.argv[2]]; V.check_schema(s)\n"
      "for e in sorted(V(s).iter_errors(json.load(open(sys.argv[3]))), key=str):\n"
      "    print(\"/\".join(map(str, e.absolute_path)) + \": \" + e.message)\n' " +
      schemas + " '" + name + "' " + file);
  EXPECT_EQ(o.rc, 0) << "python3-jsonschema missing? (scripts/setup.sh installs it)\n" << o.output;
  return o.output;
}

TEST(RunDocuments, WhatWetsimWritesIsWhatTheReadersAndSchemasAccept) {
  const std::string dir = wetsim::testing::fresh_dir("documents");
  const auto formats = sh(kWetsim + " formats");
  ASSERT_EQ(formats.rc, 0) << formats.output;
  const std::string schemas = dir + "/formats.json";
  std::ofstream(schemas) << formats.output;

  // A fixed run: outcome is its verdict, status only says it ended.
  wetsim::RunSpec trial = wetsim::testing::small_ramp_spec("verlet");
  trial.forcing.stages = {wetsim::testing::fixed_stage(0.05, 6)};
  const auto run = sh(kWetsim + " run " + write_spec(dir, trial) + " --out " + dir + "/r --quiet");
  ASSERT_EQ(run.rc, 0) << run.output;
  const json r = read_json(dir + "/r/" + kResultFile);
  EXPECT_EQ(result_checksum_problem(r), "");
  const ResultDocument d = read_result(r, "result.json");
  EXPECT_EQ(d.format, kResultFormat);
  EXPECT_EQ(d.status, kStatusDone);
  ASSERT_EQ(d.steps.size(), 1u);
  EXPECT_EQ(*d.outcome, d.steps.back().state);
  EXPECT_EQ(schema_errors(schemas, "result.json", dir + "/r/" + kResultFile), "");
  const json p = read_json(dir + "/r/" + kProgressFile);
  const auto progress = read_document<ProgressDocument>(p, "progress.json");
  EXPECT_EQ(progress.step, d.steps_taken);
  EXPECT_EQ(schema_errors(schemas, "progress.json", dir + "/r/" + kProgressFile), "");

  // The batch's answers: one per line, in order, a refusal as {"error"}.
  wetsim::RunSpec wide = wetsim::testing::small_ramp_spec("verlet");
  wide.numerics.threads = 2;
  wide.preparation.seed = 7;
  {
    std::ofstream batch(dir + "/batch.jsonl");
    batch << wetsim::spec_to_json(wide).dump() << "\n"
          << wetsim::spec_to_json(trial).dump() << "\n"
          << R"({"model": {"phi": 2}})" << "\n";
  }
  const auto answers = sh(kWetsim + " spec --batch < " + dir + "/batch.jsonl");
  ASSERT_EQ(answers.rc, 0) << answers.output;
  std::istringstream lines(answers.output);
  std::string line;
  std::vector<SpecReply> replies;
  while (std::getline(lines, line)) replies.push_back(read_spec_reply(json::parse(line), "answer"));
  ASSERT_EQ(replies.size(), 3u);
  ASSERT_TRUE(replies[0].answer.has_value());
  const SpecAnswer& a = *replies[0].answer;
  EXPECT_EQ(a.threads, 2);
  EXPECT_EQ(a.seed, 7u);
  EXPECT_EQ(a.L, 12.0);
  ASSERT_EQ(a.stages.size(), 2u);
  EXPECT_EQ(a.stages[0].kind, kStageRampDown);
  EXPECT_EQ(a.stages[1].kind, kStageRampUp);
  // The ramp down: its initial hold at 0.04, then 0.03 and 0.02, 4 tau each.
  EXPECT_NEAR(a.stages[0].duration, 12.0, 1e-9);
  ASSERT_TRUE(replies[1].answer.has_value());
  EXPECT_EQ(replies[1].answer->hash, d.spec_hash);
  ASSERT_EQ(replies[1].answer->stages.size(), 1u);
  EXPECT_EQ(replies[1].answer->stages[0].kind, kStageFixed);
  EXPECT_EQ(replies[1].answer->stages[0].duration, 6.0);  // as the spec says it
  EXPECT_EQ(replies[1].answer->n_disks, d.n_disks);
  EXPECT_FALSE(replies[2].answer.has_value());
  EXPECT_NE(replies[2].error.find("model.phi"), std::string::npos) << replies[2].error;
  std::ofstream(dir + "/answer.json") << answers.output.substr(0, answers.output.find('\n'));
  EXPECT_EQ(schema_errors(schemas, "spec --batch", dir + "/answer.json"), "");
}

}  // namespace
}  // namespace wetcontract
