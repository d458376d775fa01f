// The adaptive measurements of wetsweep: F_s by bisection over fixed-force trials, and F_f
// from fluidization branches of solidified snapshots. The planner's rule on its own (which
// trials next, when a bracket is closed), then tiny studies end to end: a bisection closes a
// verified bracket, a relaunch adds nothing, kill -9 of the driver mid-bisection and resume
// ends with the uninterrupted study's chains and trials; branches start from their parent's
// snapshot and the store keeps where each came from; bad adaptive studies exit 2.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "plans/bisection_plan.h"
#include "shell.h"
#include "study/study.h"
#include "study/study_warnings.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;
using wetsweep::next_trials;

const std::string kSweep = WETSWEEP_EXE;

std::string fresh(const std::string& name) {
  return wetsim::testing::fresh_test_dir("wetsweep_adaptive", name);
}

std::string db(const std::string& dir) { return dir + "/store/wetsweep.sqlite"; }

std::string write(const std::string& dir, const std::string& name, const json& j) {
  const std::string path = dir + "/" + name + ".json";
  std::ofstream(path) << j.dump(2);
  return path;
}

json results(const std::string& dir, const std::string& study) {
  const Outcome o = sh(kSweep + " --db " + db(dir) + " results " + study + " --json");
  EXPECT_EQ(o.rc, 0) << o.output;
  return json::parse(o.output.substr(o.output.find('{')));
}

// Two chains (seeds) at L = 12, where F_s ~ 0.01: trials of 200 tau, about 0.3 s each.
json bisection_study(int trials_per_round = 0) {
  json b = {{"low", 0.004},
            {"high", 0.032},
            {"tolerance", 0.004},
            {"duration", 200},
            {"arrested_time", 50}};
  if (trials_per_round > 0) b["trials_per_round"] = trials_per_round;
  return {
      {"name", "bis"},
      {"measurement", "F_s_bisection"},
      {"base", {{"model", {{"L", 12}, {"phi", 0.7}}}, {"preparation", {{"inflation_time", 5}}}}},
      {"bisection", b},
      {"axes", {{"preparation.seed", {1, 2}}}}};
}

TEST(BisectionRule, CutsTheBracketIntoEqualPartsOnTheGrid) {
  const auto s = next_trials({0.004}, {0.032}, 0.004, 3);
  EXPECT_FALSE(s.closed);
  EXPECT_EQ(s.low, 0.004);
  EXPECT_EQ(s.high, 0.032);
  ASSERT_EQ(s.next.size(), 3u);
  EXPECT_DOUBLE_EQ(s.next[0], 0.011);
  EXPECT_DOUBLE_EQ(s.next[1], 0.018);
  EXPECT_DOUBLE_EQ(s.next[2], 0.025);
  for (double x : s.next) {  // on the grid of tolerance / 16
    EXPECT_NEAR(x / (0.004 / 16), std::round(x / (0.004 / 16)), 1e-9);
  }
}

TEST(BisectionRule, ClosesWithinToleranceAndWidensABadBracket) {
  auto s = next_trials({0.004, 0.011}, {0.0145, 0.032}, 0.004, 1);
  EXPECT_TRUE(s.closed);
  EXPECT_EQ(s.low, 0.011);
  EXPECT_EQ(s.high, 0.0145);
  EXPECT_TRUE(s.next.empty());
  s = next_trials({0.004, 0.011}, {0.0155}, 0.004, 1);  // 0.0045 wide: one more cut
  EXPECT_FALSE(s.closed);
  ASSERT_EQ(s.next.size(), 1u);
  EXPECT_GT(s.next[0], 0.011);
  EXPECT_LT(s.next[0], 0.0155);
  s = next_trials({0.004, 0.008}, {}, 0.001, 2);  // arrested everywhere: look higher
  ASSERT_EQ(s.next.size(), 1u);
  EXPECT_DOUBLE_EQ(s.next[0], 0.016);
  s = next_trials({}, {0.004, 0.01}, 0.001, 2);  // fluid everywhere: look lower
  ASSERT_EQ(s.next.size(), 1u);
  EXPECT_DOUBLE_EQ(s.next[0], 0.002);
  // A fluid trial below an arrested one (still flowing after every extension the plan
  // allowed) is counted, not used: arrest is absorbing, so the bracket trusts it, [0.02,
  // 0.032]; the bracket that trusting the fluid trial would give is kept for the report.
  // (The rule before issue 9 returned [0.004, 0.012] here: biased low.)
  s = next_trials({0.004, 0.02}, {0.012, 0.032}, 0.001, 1);
  EXPECT_EQ(s.non_monotone, 1);
  EXPECT_EQ(s.low, 0.02);
  EXPECT_EQ(s.high, 0.032);
  EXPECT_EQ(s.fluid_low, 0.004);
  EXPECT_EQ(s.fluid_high, 0.012);
  // The highest trial arrested, with a fluid one below it: F_s lies above; widen upward.
  s = next_trials({0.004, 0.02}, {0.012}, 0.001, 1);
  EXPECT_EQ(s.non_monotone, 1);
  ASSERT_EQ(s.next.size(), 1u);
  EXPECT_DOUBLE_EQ(s.next[0], 0.04);
}

// Which fluid trials the plan extends: those below the highest arrested force, while they
// have had fewer than max_extensions. Before issue 9 none was: the fluid trial stayed the
// bracket's upper end and F_s came out low.
TEST(BisectionRule, ExtendsFluidTrialsBelowAnArrestedOne) {
  using wetsweep::fluid_to_extend;
  EXPECT_EQ(fluid_to_extend({0.004, 0.02}, {{0.012, 0}, {0.032, 0}}, 2),
            std::vector<double>{0.012});
  EXPECT_EQ(fluid_to_extend({0.004, 0.02}, {{0.012, 2}, {0.032, 0}}, 2),
            std::vector<double>{});  // extended as far as allowed: now non-monotone
  EXPECT_EQ(fluid_to_extend({0.004, 0.008}, {{0.012, 0}, {0.032, 0}}, 2),
            std::vector<double>{});  // monotone: nothing to extend
  EXPECT_EQ(fluid_to_extend({}, {{0.012, 0}}, 2), std::vector<double>{});
  EXPECT_EQ(fluid_to_extend({0.03}, {{0.01, 0}, {0.02, 1}}, 1), std::vector<double>{0.01});
}

// confirm_extensions = 1: a chain closes only once its bracket's fluid end has flowed for
// twice the duration, run as a continuation of that trial (its provenance in the store, its
// worker started from the trial's continuation state).
TEST(BisectionStudy, FluidEndIsExtendedBeforeTheChainCloses) {
  const std::string dir = fresh("extend");
  json def = bisection_study(2);
  def["name"] = "bis";
  def["axes"]["preparation.seed"] = {1};
  def["bisection"]["max_extensions"] = 1;
  def["bisection"]["confirm_extensions"] = 1;
  const std::string study = write(dir, "bis", def);
  Outcome o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  ASSERT_EQ(o.rc, 0) << o.output;
  const json r = results(dir, "bis");
  ASSERT_EQ(r["bisection_chains"].size(), 1u);
  const json& c = r["bisection_chains"][0];
  ASSERT_EQ(c["state"], "closed") << c.dump(1);
  std::map<std::string, json> runs;
  for (const auto& run : r["runs"]) runs[run["run_id"]] = run;
  int extended_high = 0;
  for (const auto& t : c["trials"]) {
    if (t["extension"] == 0) continue;
    const json& run = runs.at(t["run_id"]);
    ASSERT_TRUE(run.contains("continues")) << run.dump(1);
    EXPECT_EQ(run["extension"], t["extension"]);
    // Its source is the same force's trial one extension shorter.
    bool source_found = false;
    for (const auto& u : c["trials"]) {
      source_found = source_found || (u["run_id"] == run["continues"] && u["F_e"] == t["F_e"] &&
                                      u["extension"].get<int>() + 1 == t["extension"].get<int>());
    }
    EXPECT_TRUE(source_found) << t.dump();
    std::ifstream log(dir + "/store/wetsweep.sqlite.runs/" + t["run_id"].get<std::string>() + "/worker.log");
    const std::string text((std::istreambuf_iterator<char>(log)), {});
    EXPECT_NE(text.find("continues"), std::string::npos) << text;
    if (t["F_e"] == c["high"] && t["outcome"] == "fluid") ++extended_high;
  }
  EXPECT_EQ(extended_high, 1) << c.dump(1);
  o = sh(kSweep + " --db " + db(dir) + " results bis");
  EXPECT_NE(o.output.find("f+1"), std::string::npos) << o.output;
}

// Without bisection.duration each L gets max(1000, 25 L) tau (the arrest times grow with L);
// that default needs model.L, and says so when it is missing.
TEST(BisectionStudy, DefaultTrialDurationGrowsWithL) {
  json def = bisection_study();
  def["bisection"].erase("duration");
  def["axes"] = {{"model.L", {12, 40, 80, 120}}};
  def["base"]["model"].erase("L");
  std::map<double, double> got;
  for (const auto& r : wetsweep::expand(wetsweep::study_from_json(def, "d.json"))) {
    got[r.point["model.L"].get<double>()] = r.bisection->duration;
  }
  EXPECT_EQ(got, (std::map<double, double>{{12, 1000}, {40, 1000}, {80, 2000}, {120, 3000}}));
  def["axes"] = {{"preparation.seed", {1}}};
  try {
    wetsweep::expand(wetsweep::study_from_json(def, "d.json"));
    ADD_FAILURE() << "a default duration without model.L was accepted";
  } catch (const wetsweep::StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("bisection.duration"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("model.L"), std::string::npos) << e.what();
  }
}

// The dry run of a bisection gives its rounds as the plan runs them: round 0 (both ends and k
// cuts per chain, k as launch chooses it for the workers), then about log_{k+1}(range /
// tolerance) - 1 rounds of k; the real launch's chains take that many rounds, extensions aside.
TEST(BisectionStudy, DryRunGivesRoundZeroAndTheRoundsAfterIt) {
  const std::string dir = fresh("bis_dry");
  const std::string s = kSweep + " --db " + db(dir) + " --jobs 2 ";
  const std::string file = write(dir, "bis", bisection_study());  // range 0.028, tolerance 0.004
  Outcome o = sh(s + "launch --dry-run " + file);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("bisection: 2 chains; round 0 runs 6 trials (3 per chain: both ends "
                          "and 1 cut), then about 2 more rounds of 1 trial per chain (log_2 of "
                          "range / tolerance): about 10 trials"),
            std::string::npos)
      << o.output;
  ASSERT_EQ(sh(s + "launch " + file).rc, 0);
  const json r = results(dir, "bis");
  ASSERT_EQ(r["bisection_chains"].size(), 2u) << r.dump();
  for (const auto& c : r["bisection_chains"]) EXPECT_EQ(c["rounds"], 3) << c.dump();
}

// launch --register-only of a bisection registers its round 0 (both ends of each chain and the
// cuts between), so that status shows work left and says the study has not started; resume
// then runs the bisection to its end.
TEST(BisectionStudy, RegisterOnlyRegistersRoundZeroAndStatusSaysNotStarted) {
  const std::string dir = fresh("bis_register");
  const std::string s = kSweep + " --db " + db(dir) + " --jobs 2 ";
  Outcome o = sh(s + "launch --register-only " + write(dir, "bis", bisection_study(1)));
  ASSERT_EQ(o.rc, 0) << o.output;
  // two chains, each its two ends and one cut (trials_per_round 1)
  EXPECT_NE(o.output.find("study bis registered: 6 runs (the first round; later rounds as "
                          "results come)"),
            std::string::npos)
      << o.output;
  o = sh(s + "status bis");
  EXPECT_NE(o.output.find("study bis: pending 6, running 0, interrupted 0, done 0, failed 0 "
                          "(not started: "),
            std::string::npos)
      << o.output;
  ASSERT_EQ(sh(s + "resume bis").rc, 0);
  const json r = results(dir, "bis");
  ASSERT_EQ(r["bisection_chains"].size(), 2u) << r.dump();
  for (const auto& c : r["bisection_chains"]) EXPECT_EQ(c["state"], "closed") << c.dump();
}

// A trial shorter than the default max(1000, 25 L) is warned with the rule, per L, and one at or
// above it is not; the dry run says it too.
TEST(BisectionStudy, ShortTrialsAreWarnedWithTheRule) {
  json def = bisection_study();  // 200 tau at L = 12
  def["axes"] = {{"model.L", {12, 80}}, {"preparation.seed", {1}}};
  def["base"]["model"].erase("L");
  def["bisection"]["duration"] = 1500;
  const auto w = wetsweep::study_warnings(wetsweep::study_from_json(def, "d.json"));
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("study d.json: bisection.duration = 1500 tau is below the default "
                      "max(1000, 25 L) = 2000 tau at L = 80"),
            std::string::npos)
      << w[0];
  def["bisection"]["duration"] = 2000;
  EXPECT_TRUE(wetsweep::study_warnings(wetsweep::study_from_json(def, "d.json")).empty());
  const std::string dir = fresh("bis_short");
  const Outcome o =
      sh(kSweep + " --db " + db(dir) + " launch --dry-run " + write(dir, "short", bisection_study()));
  EXPECT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("wetsweep: warning: study " + dir + "/short.json: bisection.duration = "
                          "200 tau is below the default max(1000, 25 L) = 1000 tau at L = 12"),
            std::string::npos)
      << o.output;
}

// The bracket's settings are checked once, by one reader with one set of messages: a bad value
// given as an axis is told as the same bad value in the study's "bisection" section is, and a
// relation between keys broken by an axis as the section's would be, at its state point.
TEST(BisectionStudy, AnAxisValueMeetsTheSectionsOwnChecksAndMessages) {
  const auto message = [](const json& def) {
    try {
      wetsweep::expand(wetsweep::study_from_json(def, "one.json"));
    } catch (const wetsweep::StudyError& e) {
      const std::string m = e.what();
      return m.substr(m.find(": ", m.find(": ") + 2) + 2);  // after "study F: WHERE: "
    }
    return std::string("accepted");
  };
  for (const auto& [key, bad] : std::vector<std::pair<std::string, json>>{
           {"low", -1}, {"duration", "long"}, {"max_extensions", 11}, {"max_rounds", 1}}) {
    json in_section = bisection_study();
    in_section["bisection"][key] = bad;
    json as_axis = bisection_study();
    as_axis["axes"]["bisection." + key] = {bad};
    EXPECT_NE(message(in_section), "accepted") << key;
    EXPECT_EQ(message(as_axis), message(in_section)) << key;
  }
  json def = bisection_study();
  def["axes"]["bisection.confirm_extensions"] = {3};  // max_extensions stays 2
  EXPECT_EQ(message(def).rfind("must not exceed max_extensions = 2 (got 3) at ", 0), 0u)
      << message(def);
  def = bisection_study();
  def["bisection"]["confirm_extensions"] = 3;
  EXPECT_EQ(message(def), "must not exceed max_extensions = 2 (got 3)");
}

// A bracket per state point: "bisection.*" axes (here zipped with phi) set the chain's
// settings and stay out of the spec and the state point; elsewhere they are refused.
TEST(BisectionStudy, BracketPerStatePointFromZippedAxes) {
  json def = bisection_study();
  def["zip"] = {{{"model.phi", {0.6, 0.8}},
                 {"bisection.low", {0.002, 0.01}},
                 {"bisection.high", {0.01, 0.05}},
                 {"bisection.tolerance", {0.001, 0.005}},
                 {"bisection.confirm_extensions", {0, 1}}}};
  const auto runs = wetsweep::expand(wetsweep::study_from_json(def, "zip.json"));
  ASSERT_EQ(runs.size(), 4u);  // 2 phi x 2 seeds
  for (const auto& r : runs) {
    ASSERT_TRUE(r.bisection);
    const bool dense = r.point["model.phi"] == 0.8;
    EXPECT_EQ(r.bisection->low, dense ? 0.01 : 0.002);
    EXPECT_EQ(r.bisection->high, dense ? 0.05 : 0.01);
    EXPECT_EQ(r.bisection->tolerance, dense ? 0.005 : 0.001);
    EXPECT_EQ(r.bisection->confirm_extensions, dense ? 1 : 0);
    EXPECT_EQ(r.bisection->max_extensions, 2);  // not an axis: the default
    EXPECT_EQ(r.bisection->duration, 200);      // not an axis: the study's
    EXPECT_FALSE(r.point.contains("bisection.low"));
    EXPECT_FALSE(r.spec.contains("bisection"));
  }
  def["zip"][0]["bisection.confirm_extensions"] = {0, 3};  // beyond max_extensions = 2
  EXPECT_THROW(wetsweep::expand(wetsweep::study_from_json(def, "zip.json")), wetsweep::StudyError);
  def["zip"][0].erase("bisection.confirm_extensions");
  def["zip"][0]["bisection.high"] = {0.001, 0.05};  // below low at phi = 0.6
  EXPECT_THROW(wetsweep::expand(wetsweep::study_from_json(def, "zip.json")), wetsweep::StudyError);
  def["zip"][0].erase("bisection.high");
  def["zip"][0]["bisection.width"] = {1, 2};
  try {
    wetsweep::expand(wetsweep::study_from_json(def, "zip.json"));
    ADD_FAILURE() << "unknown bisection setting accepted";
  } catch (const wetsweep::StudyError& e) {
    // Read by the section's own reader: its message, with the keys an axis may set.
    EXPECT_NE(std::string(e.what()).find("zip[0].bisection.width[0]: unknown key (allowed: "
                                         "arrested_time, confirm_extensions, duration, high, low,"),
              std::string::npos)
        << e.what();
  }
}

TEST(BisectionStudy, ClosesAVerifiedBracketAndRelaunchAddsNothing) {
  const std::string dir = fresh("bis");
  const std::string study = write(dir, "bis", bisection_study());
  Outcome o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  ASSERT_EQ(o.rc, 0) << o.output;
  const json r = results(dir, "bis");
  ASSERT_EQ(r["bisection_chains"].size(), 2u) << r.dump(1);
  std::map<std::string, json> runs;
  for (const auto& run : r["runs"]) runs[run["run_id"]] = run;
  for (const auto& c : r["bisection_chains"]) {
    ASSERT_EQ(c["state"], "closed") << c.dump(1);
    const double lo = c["low"], hi = c["high"];
    EXPECT_LE(hi - lo, 0.004 * (1 + 1e-9));
    EXPECT_DOUBLE_EQ(c["F_s"].get<double>(), 0.5 * (lo + hi));
    // The bracket is verified: the trial at low arrested, the one at high stayed fluid, and
    // every trial is on its side of the bracket.
    bool low_seen = false, high_seen = false, ends_seen[2] = {false, false};
    for (const auto& t : c["trials"]) {
      const double f = t["F_e"];
      const std::string outcome = t["outcome"];
      EXPECT_EQ(runs.at(t["run_id"])["outcome"], outcome);
      if (f == lo) low_seen = outcome == "arrested";
      if (f == hi) high_seen = outcome == "fluid";
      if (f == 0.004) ends_seen[0] = outcome == "arrested";
      if (f == 0.032) ends_seen[1] = outcome == "fluid";
      if (f < lo) {
        EXPECT_EQ(outcome, "arrested") << f;
      }
      if (f > hi) {
        EXPECT_EQ(outcome, "fluid") << f;
      }
    }
    EXPECT_TRUE(low_seen && high_seen && ends_seen[0] && ends_seen[1]) << c.dump(1);
  }
  ASSERT_EQ(r["points"].size(), 1u);
  EXPECT_EQ(r["points"][0]["n_Fs"], 2);  // one F_s per chain
  const std::size_t n_runs = r["runs"].size();
  o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("0 runs to do"), std::string::npos) << o.output;
  EXPECT_EQ(results(dir, "bis")["runs"].size(), n_runs);
  o = sh(kSweep + " --db " + db(dir) + " results bis");
  EXPECT_NE(o.output.find("bisection chains (2)"), std::string::npos) << o.output;
}

// The chains, their trials and every trial's outcome, keyed by run id.
json chain_table(const std::string& dir) {
  json r = results(dir, "bis");
  json out = r["bisection_chains"];
  for (auto& c : out) c.erase("chain");  // the same in both stores anyway
  return out;
}

TEST(BisectionStudy, KillMinusNineMidBisectionThenResumeEndsAsUninterrupted) {
  const std::string ref = fresh("bis_ref"), dir = fresh("bis_kill");
  const json def = bisection_study(1);  // one trial per round: several rounds to interrupt
  ASSERT_EQ(sh(kSweep + " --db " + db(ref) + " --jobs 2 launch " + write(ref, "bis", def)).rc, 0);
  const std::string study = write(dir, "bis", def);
  Outcome o =
      sh("timeout -s KILL 1.2 " + kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  EXPECT_NE(o.rc, 0);
  const json partial = results(dir, "bis");
  bool open = false;
  // value(): before any chain is registered (a slow build) there is no such key, and a const
  // operator[] on a missing key is undefined.
  for (const auto& c : partial.value("bisection_chains", json::array()))
    open = open || c["state"] == "open";
  EXPECT_TRUE(open) << "the bisection finished before the kill";
  o = sh(kSweep + " --db " + db(dir) + " --jobs 2 resume");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(chain_table(ref), chain_table(dir));
  EXPECT_EQ(results(ref, "bis")["runs"].size(), results(dir, "bis")["runs"].size());
}

json branch_study(const json& branch_forcing) {
  return {{"name", "br"},
          {"measurement", "F_f_branches"},
          {"base",
           {{"model", {{"L", 12}, {"phi", 0.7}}},
            {"preparation", {{"inflation_time", 5}}},
            {"forcing",
             {{"schedule", "ramp"},
              {"start", 0.03},
              {"stop", 0.002},
              {"step", 0.004},
              {"hold", 40},
              {"initial_hold", 40},
              {"stop_at_transition", true}}}}},
          {"branches", {{"count", 3}, {"velocity_noise", 1e-3}, {"forcing", branch_forcing}}},
          {"axes", {{"preparation.seed", {1, 2}}}}};
}

const json kRampUp = {{"schedule", "ramp"},
                      {"start", 0.006},
                      {"stop", 0.06},
                      {"step", 0.004},
                      {"hold", 40},
                      {"initial_hold", 40},
                      {"stop_at_transition", true}};

TEST(BranchStudy, BranchesStartFromTheirParentsSnapshotAndAreAveraged) {
  const std::string dir = fresh("br");
  const std::string study = write(dir, "br", branch_study(kRampUp));
  Outcome o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  ASSERT_EQ(o.rc, 0) << o.output;
  const json r = results(dir, "br");
  int parents = 0, branches = 0;
  std::set<std::string> parent_ids, branch_seeds;
  std::map<std::string, std::set<int>> indices;
  for (const auto& run : r["runs"]) {
    EXPECT_EQ(run["state"], "done") << run.dump();
    if (!run.contains("parent")) {
      ++parents;
      parent_ids.insert(run["run_id"].get<std::string>());
      EXPECT_TRUE(run.contains("F_s")) << run.dump();
      continue;
    }
    ++branches;
    EXPECT_TRUE(run.contains("F_f")) << run.dump();
    const std::string parent = run["parent"];
    EXPECT_EQ(run["snapshot_file"], "../" + parent + "/run.h5");
    indices[parent].insert(run["branch"].get<int>());
    // The branch's own spec names the same snapshot, and the file is where it says.
    std::ifstream in(fs::path(dir) / "store" / "wetsweep.sqlite.runs" / run["run_id"].get<std::string>() / "spec.json");
    const json spec = json::parse(in);
    EXPECT_EQ(spec["preparation"]["protocol"], "snapshot");
    EXPECT_EQ(spec["preparation"]["snapshot_file"], run["snapshot_file"]);
    EXPECT_EQ(spec["preparation"]["velocity_noise"], 1e-3);
    EXPECT_TRUE(fs::exists(fs::path(dir) / "store" / "wetsweep.sqlite.runs" / parent / "run.h5"));
  }
  EXPECT_EQ(parents, 2);
  EXPECT_EQ(branches, 6);
  for (const auto& p : parent_ids) EXPECT_EQ(indices[p], (std::set<int>{0, 1, 2})) << p;
  ASSERT_EQ(r["points"].size(), 1u);
  EXPECT_EQ(r["points"][0]["n_Fs"], 2);
  EXPECT_EQ(r["points"][0]["n_Ff"], 6);
  // F_f is measured from the solid, so above the force at which the parents solidified.
  EXPECT_GT(r["points"][0]["Ff_mean"].get<double>(), r["points"][0]["Fs_mean"].get<double>());
  // The threshold model's F_f counts packings, not branches: two seeds, each branch's ramp
  // bracket two trials of its parent's packing.
  const json& model = r["points"][0]["fluidization_model"];
  EXPECT_EQ(model["seeds"], 2) << model.dump();
  EXPECT_EQ(model["trials"], 12) << model.dump();
  ASSERT_TRUE(model["F_f"].is_number()) << model.dump();
  EXPECT_LE(model["F_f_low"].get<double>(), model["F_f"].get<double>());
  EXPECT_GE(model["F_f_high"].get<double>(), model["F_f"].get<double>());
  o = sh(kSweep + " --db " + db(dir) + " results br --csv");
  EXPECT_NE(o.output.find("Ff_model,Ff_model_low,Ff_model_high,Ff_model_method,Ff_packings"),
            std::string::npos) << o.output;
  o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  EXPECT_NE(o.output.find("0 runs to do"), std::string::npos) << o.output;
  EXPECT_EQ(results(dir, "br")["runs"].size(), 8u);
  // Fewer branches: the study holds branches 0 and 1 of each parent; the third stays stored
  // and comes back, computed, when the count grows again.
  json fewer = branch_study(kRampUp);
  fewer["branches"]["count"] = 2;
  o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + write(dir, "br_fewer", fewer));
  ASSERT_EQ(o.rc, 0) << o.output;
  json r2 = results(dir, "br");
  EXPECT_EQ(r2["runs"].size(), 6u);
  EXPECT_EQ(r2["points"][0]["n_Ff"], 4);
  for (const auto& run : r2["runs"]) {
    if (run.contains("branch")) {
      EXPECT_LT(run["branch"].get<int>(), 2) << run.dump();
    }
  }
  o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + study);
  EXPECT_NE(o.output.find("0 runs to do"), std::string::npos) << o.output;
  EXPECT_EQ(results(dir, "br")["runs"].size(), 8u);
  // Another study branching the same parents with another ramp gets its own branches (the
  // parents are shared by content and not run again).
  json other = branch_study(kRampUp);
  other["name"] = "br_other";
  other["branches"]["forcing"]["stop"] = 0.08;
  o = sh(kSweep + " --db " + db(dir) + " --jobs 2 launch " + write(dir, "br_other", other));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("6 runs to do"), std::string::npos) << o.output;
  const json r3 = results(dir, "br_other");
  EXPECT_EQ(r3["runs"].size(), 8u);
  std::set<std::string> mine, theirs;
  for (const auto& run : r3["runs"]) {
    if (run.contains("parent")) mine.insert(run["run_id"].get<std::string>());
  }
  const json r_br =
      results(dir, "br");  // not results(...)["runs"] in the loop: a dangling temporary
  for (const auto& run : r_br["runs"]) {
    if (run.contains("parent")) theirs.insert(run["run_id"].get<std::string>());
  }
  for (const auto& id : mine) EXPECT_FALSE(theirs.count(id)) << id;
}

// A design study at L = 12: the trials' keys of a bisection, a gapless seed pool, a target.
json design_study() {
  return {
      {"name", "des"},
      {"measurement", "F_s_design"},
      {"base", {{"model", {{"L", 12}, {"phi", 0.7}}}, {"preparation", {{"inflation_time", 5}}}}},
      {"bisection", {{"low", 0.004}, {"high", 0.032}, {"duration", 200}, {"arrested_time", 50}}},
      {"design", {{"target", 0.05}, {"budget_tau", 1000}}},
      {"axes", {{"preparation.seed", {{"from", 1}, {"to", 4}}}}}};
}

// The first round a dry run lists is the one launch registers: the same run ids, seeds and
// forces, for a bisection (round 0) and for the design (its first packings); and the dry run
// writes nothing, not even a store.
TEST(AdaptiveStudies, TheDryRunsFirstRoundIsTheOneLaunchRegisters) {
  for (const json& def : {bisection_study(), design_study()}) {
    const std::string dir = fresh("first_round_" + def["name"].get<std::string>());
    const std::string s = kSweep + " --db " + db(dir) + " --jobs 2 ";
    const std::string file = write(dir, def["name"], def);
    const Outcome dry = sh(s + "launch --dry-run " + file);
    ASSERT_EQ(dry.rc, 0) << dry.output;
    EXPECT_FALSE(fs::exists(db(dir)));
    // Timed at the speed two workers get now: two benches at once, under the current load.
    EXPECT_NE(dry.output.find("particle-steps/s from 2 wetsim benches run at once now, under "
                              "this machine's current load"),
              std::string::npos)
        << dry.output;
    // "  <run id> seed <s> F_e <f> <point>" under the line that announces the first round
    std::set<std::pair<std::string, std::string>> listed;  // run id, "seed F_e"
    const std::regex line(R"re(\n  ([0-9a-f]{16}) seed (\d+) +F_e ([0-9.e-]+) )re");
    const auto from = dry.output.find(" first: ");
    ASSERT_NE(from, std::string::npos) << dry.output;
    const std::string tail = dry.output.substr(from);
    for (auto m = std::sregex_iterator(tail.begin(), tail.end(), line); m != std::sregex_iterator(); ++m)
      listed.insert({(*m)[1], std::string((*m)[2]) + " " + std::string((*m)[3])});
    ASSERT_FALSE(listed.empty()) << dry.output;
    ASSERT_EQ(sh(s + "launch --register-only " + file).rc, 0);
    const json r = results(dir, def["name"]);
    std::set<std::pair<std::string, std::string>> registered;
    for (const json& c : r["bisection_chains"])
      for (const json& t : c["trials"])
        registered.insert({t["run_id"], fmt::format("{} {:g}", c["seed"].get<int>(), t["F_e"].get<double>())});
    EXPECT_EQ(listed, registered) << dry.output << "\n" << r.dump();
  }
}


// `launch` of the study `def` in dir exits 2 with a message holding `expect`.
void expect_refused(const std::string& dir, const json& def, const std::string& expect) {
  const Outcome o = sh(kSweep + " --db " + db(dir) + " launch " + write(dir, "bad", def));
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find(expect), std::string::npos)
      << "expected '" << expect << "' in " << o.output;
}

TEST(AdaptiveStudies, BadDesignsExit2NamingTheField) {
  const std::string dir = fresh("bad_design");
  const auto refused = [&](const json& def, const std::string& expect) {
    expect_refused(dir, def, expect);
  };
  json d = design_study();
  d["bisection"]["tolerance"] = 0.001;  // a design chooses its own grid
  refused(d, "bisection.tolerance: unknown key");
  d = design_study();
  d["design"]["target"] = 1.5;
  refused(d, "design.target: must be below 1");
  d = design_study();
  d["design"]["tagret"] = 0.02;
  refused(d, "design.tagret: unknown key");
  d = design_study();
  d["axes"]["preparation.seed"] = {1, 2, 4};
  refused(d, "axes.preparation.seed: a design draws its seeds in order");
  d = design_study();
  d["design"]["min_seeds"] = 5;
  refused(d, "design.min_seeds: 5 seeds asked for, but the seed axis gives only 4");
  json b = bisection_study();
  b["design"] = {{"target", 0.02}};
  refused(b, "design: only allowed with measurement \"F_s_design\"");
}

TEST(AdaptiveStudies, BadDefinitionsExit2NamingTheField) {
  const std::string dir = fresh("bad");
  const auto refused = [&](const json& def, const std::string& expect) {
    expect_refused(dir, def, expect);
  };
  json b = bisection_study();
  b.erase("bisection");
  refused(b, "bisection: missing");
  b = bisection_study();
  b["bisection"]["high"] = 0.001;
  refused(b, "bisection.high: must exceed low");
  b = bisection_study();
  b["bisection"]["tolerance"] = -1;
  refused(b, "bisection.tolerance: must be a number > 0");
  b = bisection_study();
  b["bisection"]["widht"] = 2;
  refused(b, "bisection.widht: unknown key");
  b = bisection_study();  // a misspelt required key: named as what it probably is
  b["bisection"]["tolerence"] = b["bisection"]["tolerance"];
  b["bisection"].erase("tolerance");
  refused(b, "bisection.tolerance: missing; the study has \"tolerence\": is that \"tolerance\" misspelt?");
  b = bisection_study();
  b["bisectoin"] = b["bisection"];
  b.erase("bisection");
  refused(b, "bisectoin: unknown key; did you mean bisection?");
  b = bisection_study();
  b["base"]["forcing"] = {{"schedule", "ramp"}};
  refused(b, "base.forcing.schedule: unknown key");
  json br = branch_study(kRampUp);
  br["measurement"] = "F_s";
  refused(br, "branches: only allowed with measurement \"F_f_branches\"");
  br = branch_study({{"schedule", "ramp"}, {"start", 0.03}, {"stop", 0.01}, {"step", 0.01}});
  refused(br, "branches.forcing: needs a ramp up");
  br = branch_study({{"schedule", "ramp"}, {"start", 0.01}, {"stop", 0.03}, {"step", -1}});
  refused(br, "forcing.step");
  br = branch_study(kRampUp);
  br["branches"]["count"] = 0;
  refused(br, "branches.count: must be an integer from 1");
  json ramp = branch_study(kRampUp);
  ramp["measurement"] = "F_s";
  ramp.erase("branches");
  ramp["axes"]["bisection.low"] = {0.001};
  refused(ramp, "axes.bisection.low: bisection axes need measurement \"F_s_bisection\"");
  json f = bisection_study();
  f["figures"] = {"fig3", "fig10"};
  refused(f, "figures[1]: got \"fig10\"");
  EXPECT_FALSE(fs::exists(db(dir)));  // nothing was registered
}

}  // namespace
