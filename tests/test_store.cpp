// The SQLite store: runs are unique, ordered and move through their states; results and
// closed bisection chains aggregate into state points with the right mean and standard error;
// doubles round-trip bit for bit; and a failed transaction leaves nothing behind. (The schema
// and its migrations: test_store_schema.cpp.)
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "run_store.h"
#include "store_fixture.h"

namespace wetstore {
namespace {

using namespace wetstore::testing;

// Schema v3: a bisection chain's bracket gives its point one F_s (the midpoint) once closed,
// beside the F_s of ordinary runs; open or failed chains give none. A branch keeps its parent.
TEST_F(StoreTest, ClosedBisectionChainsAndBranchesFeedThePoints) {
  auto store = Store::open(path_);
  const auto study = store->upsert_study("bis", "{}");
  const std::string point = R"({"model.phi":0.7})";
  for (const char* id : {"t1", "t2", "parent", "child"}) {
    ASSERT_TRUE(store->insert_run(make_run(id, 1, point)));
    store->link_run(study, id);
  }
  BisectionChain c;
  c.chain = "c1";
  c.point_json = point;
  c.seed = 1;
  c.state_point = {0.7, 0.01, 18};
  c.trials_per_round = 2;
  c.tolerance = 0.001;
  c.low = 0.008;
  c.high = 0.009;
  c.state = ChainState::kClosed;
  c.rounds = 3;
  store->upsert_chain(study, c);
  BisectionChain open = c;
  open.chain = "c2";
  open.state = ChainState::kOpen;
  open.low = 0.001;
  store->upsert_chain(study, open);
  store->add_trial(study, "c1", {"t1", 0.008, 0});
  store->add_trial(study, "c1", {"t2", 0.009, 1});
  store->add_trial(study, "c1", {"t2", 0.009, 1});  // idempotent
  EXPECT_EQ(store->trials(study, "c1").size(), 2u);
  EXPECT_EQ(store->trials(study, "c1")[1].F_e, 0.009);
  store->store_result(make_result("parent", 0.0095, std::nullopt), 1, 1, 1);
  store->store_result(make_result("child", std::nullopt, 0.013), 1, 1, 1);
  store->add_branch({"child", "parent", "../parent/run.h5", -1, 0});
  store->add_branch({"child", "parent", "../parent/run.h5", -1, 0});
  store->refresh_points(study);
  const auto points = store->points(study);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].n_Fs, 2);  // the closed chain and the parent's ramp; not the open chain
  EXPECT_NEAR(points[0].Fs_mean, 0.5 * (0.0085 + 0.0095), 1e-15);
  EXPECT_EQ(points[0].n_Ff, 1);
  EXPECT_EQ(points[0].Ff_mean, 0.013);
  ASSERT_EQ(store->branches_of("parent").size(), 1u);
  EXPECT_EQ(store->branch("child")->snapshot_file, "../parent/run.h5");
  EXPECT_FALSE(store->branch("parent"));
  const auto chains = store->chains(study);
  ASSERT_EQ(chains.size(), 2u);
  EXPECT_EQ(chains[0].state, ChainState::kClosed);
  EXPECT_EQ(chains[0].midpoint(), 0.5 * (0.008 + 0.009));
  Raw raw(path_);  // stored by name, as the schema's CHECK expects
  EXPECT_EQ(raw.text("SELECT state FROM bisection_chains WHERE chain = 'c2'"), "open");
  EXPECT_EQ(chains[0].rounds, 3);
  // A trial of a run the store does not hold violates the foreign key.
  EXPECT_THROW(store->add_trial(study, "c1", {"nope", 0.01, 2}), StoreError);
}

// Schema v4: a run shared by two studies carries each study's own state point, so neither
// study shows the other's label (or an empty point) for it.
TEST_F(StoreTest, SharedRunTakesEachStudysPoint) {
  auto store = Store::open(path_);
  const auto a = store->upsert_study("a", "{}");
  const auto b = store->upsert_study("b", "{}");
  ASSERT_TRUE(store->insert_run(make_run("shared", 1, "{}")));
  store->link_run(a, "shared");                       // registered with "{}"
  store->link_run(b, "shared", R"({"model.L":18})");  // b varies L
  store->link_run(b, "shared");                       // a relink keeps b's point
  store->store_result(make_result("shared", 0.009), 1, 1, 1);
  EXPECT_EQ(store->runs(a)[0].point_json, "{}");
  EXPECT_EQ(store->runs(b)[0].point_json, R"({"model.L":18})");
  store->refresh_points(a);
  store->refresh_points(b);
  ASSERT_EQ(store->points(b).size(), 1u);
  EXPECT_EQ(store->points(b)[0].point_json, R"({"model.L":18})");
  EXPECT_EQ(store->points(b)[0].n_Fs, 1);
  EXPECT_EQ(store->points(a)[0].point_json, "{}");
}

TEST_F(StoreTest, InsertRunIsUnique) {
  auto store = Store::open(path_);
  EXPECT_TRUE(store->insert_run(make_run("r1", 5)));
  auto again = make_run("r1", 99);
  again.spec_json = R"({"other":1})";
  EXPECT_FALSE(store->insert_run(again));
  ASSERT_EQ(store->runs(std::nullopt).size(), 1u);
  EXPECT_EQ(store->run("r1")->spec_json, R"({"id":"r1"})");  // the first insert wins
  EXPECT_EQ(store->run("r1")->cost, 5);
  EXPECT_FALSE(store->run("r2"));
}

// run(), runs() and runs(study) are separate queries, each with its own column list: they
// must read a run alike, but for the point the study gives it.
TEST_F(StoreTest, EveryQueryReadsARunAlike) {
  auto store = Store::open(path_);
  const auto study = store->upsert_study("s", "{}");
  ASSERT_TRUE(store->insert_run(make_run("r", 3.5, R"({"model.phi":0.7})", 0.71)));
  store->link_run(study, "r", R"({"model.phi":0.71})");
  store->mark_running("r", "node", 77, 10.25);
  store->mark_state("r", RunState::kInterrupted, "signal 15", 75, 400, 9.5, 19.75);
  const RunRecord alone = *store->run("r");
  EXPECT_EQ(alone.state_point, (StatePoint{0.71, 0.01, 18}));
  EXPECT_EQ(alone.point_json, R"({"model.phi":0.7})");
  EXPECT_EQ(alone.host, "node");
  EXPECT_EQ(alone.attempts, 1);
  EXPECT_EQ(alone.exit_code, 75);
  EXPECT_EQ(alone.finished_at, 19.75);
  EXPECT_EQ(store->runs(std::nullopt).at(0), alone);
  RunRecord in_study = store->runs(study).at(0);
  EXPECT_EQ(in_study.point_json, R"({"model.phi":0.71})");
  in_study.point_json = alone.point_json;
  EXPECT_EQ(in_study, alone);
}

TEST_F(StoreTest, RunsOrderedByCostThenIdAndFiltered) {
  auto store = Store::open(path_);
  const auto s1 = store->upsert_study("one", "{}");
  const auto s2 = store->upsert_study("two", "{}");
  for (auto [id, cost] : {std::pair{"c", 2.0}, {"a", 7.0}, {"d", 7.0}, {"b", 1.0}}) {
    store->insert_run(make_run(id, cost));
    store->link_run(s1, id);
  }
  store->insert_run(make_run("z", 100));
  store->link_run(s2, "z");
  store->link_run(s2, "z");  // idempotent
  auto ids = [](const std::vector<RunRecord>& rs) {
    std::vector<std::string> out;
    for (const auto& r : rs) out.push_back(r.run_id);
    return out;
  };
  using V = std::vector<std::string>;
  EXPECT_EQ(ids(store->runs(s1)), (V{"a", "d", "c", "b"}));
  EXPECT_EQ(ids(store->runs(std::nullopt)), (V{"z", "a", "d", "c", "b"}));
  EXPECT_EQ(ids(store->runs(s2)), (V{"z"}));
  store->mark_running("d", "host", 42, 1.0);
  EXPECT_EQ(ids(store->runs(s1, RunState::kPending)), (V{"a", "c", "b"}));
  EXPECT_EQ(ids(store->runs(std::nullopt, RunState::kRunning)), (V{"d"}));
  EXPECT_EQ(store->upsert_study("one", R"({"changed":1})"), s1);  // same id on update
}

TEST_F(StoreTest, StateTransitionsCountAttempts) {
  auto store = Store::open(path_);
  const auto study = store->upsert_study("s", "{}");
  for (const char* id : {"r", "q"}) {
    store->insert_run(make_run(id, 1));
    store->link_run(study, id);
  }
  store->mark_running("r", "node1", 1234, 1000.25);
  auto r = *store->run("r");
  EXPECT_EQ(r.state, RunState::kRunning);
  EXPECT_EQ(r.attempts, 1);
  EXPECT_EQ(r.host, "node1");
  EXPECT_EQ(r.pid, 1234);
  EXPECT_EQ(r.started_at, 1000.25);

  store->mark_state("r", RunState::kInterrupted, "signal 15", 75, 5000, 60.5, 1060.75);
  r = *store->run("r");
  EXPECT_EQ(r.state, RunState::kInterrupted);
  EXPECT_EQ(r.pid, 0);  // cleared
  EXPECT_EQ(r.error, "signal 15");
  EXPECT_EQ(r.exit_code, 75);
  EXPECT_EQ(r.last_checkpoint_step, 5000);
  EXPECT_EQ(r.wall_seconds, 60.5);
  EXPECT_EQ(r.finished_at, 1060.75);

  store->mark_running("r", "node2", 99, 2000);
  r = *store->run("r");
  EXPECT_EQ(r.attempts, 2);
  EXPECT_EQ(r.host, "node2");
  EXPECT_EQ(r.last_checkpoint_step, 5000);  // kept for the resume

  store->mark_state("r", RunState::kFailed, "exit 3: unstable", 3, 6000, 80, 2100);
  const auto counts = store->counts(study);
  ASSERT_EQ(counts.size(), 5u);  // all five states, zero where none
  EXPECT_EQ(counts.at(RunState::kPending), 1);
  EXPECT_EQ(counts.at(RunState::kRunning), 0);
  EXPECT_EQ(counts.at(RunState::kInterrupted), 0);
  EXPECT_EQ(counts.at(RunState::kDone), 0);
  EXPECT_EQ(counts.at(RunState::kFailed), 1);

  EXPECT_THROW(store->mark_running("nope", "h", 1, 1), StoreError);
  EXPECT_THROW(store->mark_state("nope", RunState::kDone, "", 0, 0, 0, 0), StoreError);
  EXPECT_THROW(store->mark_state("q", RunState::kRunning, "", 0, 0, 0, 0), StoreError);
  EXPECT_EQ(store->run("q")->state, RunState::kPending);
}

TEST_F(StoreTest, ResultsAggregateIntoStatePoints) {
  auto store = Store::open(path_);
  const auto study = store->upsert_study("s", "{}");
  const auto other = store->upsert_study("other", "{}");
  const std::string p1 = R"({"L":18,"epsilon":0.01,"phi":0.8})";
  const std::string p2 = R"({"L":18,"epsilon":0.01,"phi":0.7})";
  const double fs[] = {0.008, 0.009, 0.010};
  for (int i = 0; i < 3; ++i) {
    const std::string id = numbered("p1_", i);
    store->insert_run(make_run(id, 1, p1, 0.8));
    store->link_run(study, id);
    store->mark_running(id, "h", 100 + i, 10);
    store->store_result(make_result(id, fs[i]), 1000 + i, 5.0, 20 + i);
  }
  store->insert_run(make_run("p2_0", 1, p2, 0.7));  // only F_f measured
  store->link_run(study, "p2_0");
  store->store_result(make_result("p2_0", std::nullopt, 0.004), 10, 1, 2);
  store->insert_run(make_run("p1_x", 1, p1, 0.8));  // another study's run: not counted
  store->link_run(other, "p1_x");
  store->store_result(make_result("p1_x", 0.5), 10, 1, 2);

  const auto run = *store->run("p1_1");
  EXPECT_EQ(run.state, RunState::kDone);
  EXPECT_EQ(run.pid, 0);
  EXPECT_EQ(run.error, "");
  EXPECT_EQ(run.last_checkpoint_step, 1001);
  EXPECT_EQ(run.finished_at, 21);
  const auto res = *store->result("p2_0");
  EXPECT_FALSE(res.F_s);
  ASSERT_TRUE(res.F_f);
  EXPECT_EQ(res.F_f->estimate, 0.004);
  EXPECT_EQ(store->results(study).size(), 4u);

  store->refresh_points(study);
  store->refresh_points(study);  // replaces, does not duplicate
  const auto points = store->points(study);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].point_json, p2);  // ordered by phi
  EXPECT_EQ(points[0].n_Fs, 0);
  EXPECT_EQ(points[0].n_Ff, 1);
  EXPECT_EQ(points[0].Ff_mean, 0.004);
  EXPECT_EQ(points[0].Ff_se, 0);  // n < 2
  const auto& p = points[1];
  EXPECT_EQ(p.point_json, p1);
  EXPECT_EQ(p.state_point.phi, 0.8);
  EXPECT_EQ(p.state_point.epsilon, 0.01);
  EXPECT_EQ(p.state_point.L, 18);
  EXPECT_EQ(p.n_Fs, 3);
  EXPECT_EQ(p.n_Ff, 0);
  // Deviations -0.001, 0, +0.001: sample variance 1e-6, sd 0.001, se = 0.001 / sqrt(3).
  EXPECT_NEAR(p.Fs_mean, 0.009, 1e-15);
  EXPECT_NEAR(p.Fs_se, 0.001 / std::sqrt(3.0), 1e-15);
  Raw raw(path_);  // absent forces are NULL in the table, not 0
  EXPECT_EQ(raw.text("SELECT COUNT(*) FROM state_points WHERE Fs_mean IS NULL"), "1");
  EXPECT_EQ(raw.text("SELECT COUNT(*) FROM results WHERE Fs IS NULL"), "1");
}

TEST_F(StoreTest, DoublesRoundTripBitForBit) {
  auto store = Store::open(path_);
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double awkward[] = {0.1, 1.0 / 3.0, 1e-300, tiny, -2.5e17, 123456789.123456789};
  int i = 0;
  for (double v : awkward) {
    auto r = make_run(numbered("d", i++), v);
    r.state_point = {v, -v, 2 * v};
    r.wall_seconds = v;
    ASSERT_TRUE(store->insert_run(r));
    store->store_result(make_result(r.run_id, v), 0, v, 1);
  }
  i = 0;
  for (double v : awkward) {
    const std::string id = numbered("d", i++);
    const auto r = *store->run(id);
    EXPECT_TRUE(same_bits(r.cost, v) && same_bits(r.wall_seconds, v)) << id;
    // Each of the three lands in its own column.
    EXPECT_TRUE(same_bits(r.state_point.phi, v) && same_bits(r.state_point.epsilon, -v) &&
                same_bits(r.state_point.L, 2 * v))
        << id;
    EXPECT_TRUE(same_bits(store->result(id)->F_s->estimate, v)) << id;
  }
}

TEST_F(StoreTest, FailedTransactionRollsBack) {
  auto store = Store::open(path_);
  EXPECT_THROW(store->transaction([&] {
    store->insert_run(make_run("gone", 1));
    throw std::runtime_error("body failed");
  }),
               std::runtime_error);
  EXPECT_FALSE(store->run("gone"));
  // A nested failure takes the whole outer transaction with it.
  EXPECT_THROW(store->transaction([&] {
    store->insert_run(make_run("outer", 1));
    store->transaction([&] {
      store->insert_run(make_run("inner", 1));
      store->mark_running("missing", "h", 1, 1);  // throws StoreError
    });
  }),
               StoreError);
  EXPECT_FALSE(store->run("outer"));
  EXPECT_FALSE(store->run("inner"));
  // And a body that succeeds commits everything, nested parts included.
  store->transaction([&] {
    store->insert_run(make_run("kept", 1));
    store->transaction([&] { store->mark_running("kept", "h", 1, 1); });
  });
  EXPECT_EQ(store->run("kept")->attempts, 1);
  Raw raw(path_);  // committed: another connection sees it
  EXPECT_EQ(raw.text("SELECT state FROM runs WHERE run_id = 'kept'"), "running");
}

TEST(RunState, NamesRoundTrip) {
  for (RunState s : {RunState::kPending, RunState::kRunning, RunState::kInterrupted,
                     RunState::kDone, RunState::kFailed}) {
    EXPECT_EQ(run_state_from(to_string(s)), s);
  }
  EXPECT_THROW(run_state_from("finished"), StoreError);
}

TEST(ChainState, NamesRoundTrip) {
  for (ChainState s : {ChainState::kOpen, ChainState::kClosed, ChainState::kFailed}) {
    EXPECT_EQ(chain_state_from(to_string(s)), s);
  }
  EXPECT_EQ(std::string(to_string(ChainState::kClosed)), "closed");
  EXPECT_THROW(chain_state_from("done"), StoreError);
}

TEST(NetworkFileSystem, TempFolderIsLocal) {
  std::string name = "untouched";
  EXPECT_FALSE(on_network_file_system((fs::temp_directory_path() / "x.sqlite").string(), &name));
  EXPECT_EQ(name, "untouched");
  EXPECT_FALSE(on_network_file_system("relative.sqlite"));
}

// Forgetting a study removes the runs that are its alone, and keeps a run another study has
// and a run that a kept run starts from (a branch's parent, an extended trial's source), up
// the chain: a kept branch keeps its parent, which keeps the trial it continues.
TEST_F(StoreTest, ForgetStudyKeepsSharedRunsAndWhatKeptRunsStartFrom) {
  auto store = Store::open(path_);
  const auto a = store->upsert_study("a", "{}");
  const auto b = store->upsert_study("b", "{}");
  for (const char* id : {"alone", "shared", "source", "parent", "branch", "chain", "ext"})
    store->insert_run(make_run(id, 1));
  for (const char* id : {"alone", "shared", "source", "parent", "chain", "ext"}) store->link_run(a, id);
  for (const char* id : {"shared", "branch"}) store->link_run(b, id);
  store->add_continuation({"parent", "source", 1});  // parent goes on from source ...
  store->add_branch({"branch", "parent", "snap.h5", 0, 0});  // ... and b's branch from parent
  store->add_continuation({"ext", "chain", 1});  // a's own extension: goes with a
  store->store_result(make_result("alone", 0.01), 1, 1, 1);
  store->store_result(make_result("shared", 0.02), 1, 1, 1);
  const std::vector<std::string> gone = store->forget_study(a);
  EXPECT_EQ(gone, (std::vector<std::string>{"alone", "chain", "ext"}));
  EXPECT_FALSE(store->study_id("a"));
  EXPECT_FALSE(store->run("alone"));
  EXPECT_FALSE(store->result("alone"));
  EXPECT_FALSE(store->continuation("ext"));
  for (const char* id : {"shared", "source", "parent", "branch"}) EXPECT_TRUE(store->run(id)) << id;
  EXPECT_EQ(store->result("shared")->F_s->estimate, 0.02);
  EXPECT_EQ(store->runs(b).size(), 2u);
  Raw raw(path_);
  EXPECT_EQ(raw.text("PRAGMA foreign_key_check"), "");
}

// Every attempt on record (schema 9): each start opens one, each booked end closes it with
// the state, exit code, reason and step; a result closes it as done.
TEST_F(StoreTest, EveryAttemptIsOnRecord) {
  auto store = Store::open(path_);
  const auto study = store->upsert_study("s", "{}");
  store->insert_run(make_run("r", 1));
  store->link_run(study, "r");
  EXPECT_TRUE(store->attempts("r").empty());
  store->mark_running("r", "node1", 4242, 100.0);
  ASSERT_EQ(store->attempts("r").size(), 1u);
  EXPECT_EQ(store->attempts("r")[0].end_state, "");  // running
  store->mark_state("r", RunState::kInterrupted, "killed by signal 9", -1, 5000, 10, 110.0);
  store->mark_running("r", "node2", 0, 120.0, "77_3");
  store->store_result(make_result("r", 0.01), 9000, 25, 130.0);
  const std::vector<Attempt> a = store->attempts("r");
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].attempt, 1);
  EXPECT_EQ(a[0].backend, "local");
  EXPECT_EQ(a[0].host, "node1");
  EXPECT_EQ(a[0].pid, 4242);
  EXPECT_EQ(a[0].started_at, 100.0);
  EXPECT_EQ(a[0].ended_at, 110.0);
  EXPECT_EQ(a[0].end_state, "interrupted");
  EXPECT_EQ(a[0].exit_code, -1);
  EXPECT_EQ(a[0].reason, "killed by signal 9");
  EXPECT_EQ(a[0].step, 5000);
  EXPECT_EQ(a[1].attempt, 2);
  EXPECT_EQ(a[1].backend, "slurm");
  EXPECT_EQ(a[1].job, "77_3");
  EXPECT_EQ(a[1].end_state, "done");
  EXPECT_EQ(a[1].ended_at, 130.0);
  EXPECT_EQ(a[1].step, 9000);
  EXPECT_EQ(store->run("r")->attempts, 2);
  // Forgetting the study takes its runs' history with them.
  store->forget_study(study);
  EXPECT_TRUE(store->attempts("r").empty());
}

}  // namespace
}  // namespace wetstore
