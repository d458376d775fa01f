// The store's schema: a new database is WAL at the current schema, an old one (version 1, version
// 5) is migrated in order with its data intact, a newer one or a file that is no database is
// refused and left alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "run_store.h"
#include "store_fixture.h"

namespace wetstore {
namespace {

using namespace wetstore::testing;

TEST_F(StoreTest, OpenCreatesCurrentSchemaInWalMode) {
  auto store = Store::open(path_);
  EXPECT_EQ(store->schema_version(), kSchemaVersion);
  EXPECT_EQ(store->path(), path_);
  EXPECT_TRUE(fs::exists(path_ + "-wal"));  // WAL file exists while a connection is open
  Raw raw(path_);
  EXPECT_EQ(raw.text("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw.text("PRAGMA user_version"), std::to_string(kSchemaVersion));
  EXPECT_EQ(raw.text("SELECT name FROM sqlite_master WHERE name = 'state_points'"), "state_points");
  EXPECT_EQ(raw.text("SELECT name FROM sqlite_master WHERE type = 'index' AND sql LIKE "
                     "'%runs%state%'"),
            "runs_by_state");
  // foreign_keys = ON on the store's connection: a link to a missing run is refused.
  const auto study = store->upsert_study("s", "{}");
  EXPECT_THROW(store->link_run(study, "no such run"), StoreError);
  // Opening again is a no-op migration.
  store.reset();
  EXPECT_EQ(Store::open(path_)->schema_version(), kSchemaVersion);
}

// A new store's run folders are a folder of its own, <store>.runs/, which follows the store
// when both move; a store made before that default (migrated from an older schema, as every
// store of before was) keeps them where they are, loose beside it. --runs still sets either.
TEST_F(StoreTest, ANewStoreKeepsItsRunFoldersInItsOwnFolderAnOldOneWhereTheyAre) {
  const std::string absolute = fs::absolute(path_).string();
  EXPECT_EQ(Store::open(path_)->runs_folder(), absolute + kRunsFolderSuffix);
  EXPECT_EQ(std::string(kRunsFolderSuffix), ".runs");
  EXPECT_THROW(Store::open(path_)->set_setting("runs_layout", "beside"), StoreError);
  const std::string old = (dir_ / "old.sqlite").string();
  Store::create_at_version(old, kSchemaVersion - 1).reset();
  EXPECT_EQ(Store::open(old)->runs_folder(), fs::absolute(old).parent_path().string());
  const std::string chosen = (dir_ / "elsewhere").string();
  auto store = Store::open((dir_ / "third.sqlite").string());
  store->set_runs_folder(chosen);
  EXPECT_EQ(store->runs_folder(), fs::absolute(chosen).lexically_normal().string());
}

TEST_F(StoreTest, MigratesVersion1WithDataIntact) {
  {
    auto v1 = Store::create_at_version(path_, 1);
    EXPECT_EQ(v1->schema_version(), 1);
    const auto study = v1->upsert_study("fig5", R"({"axes":"phi"})");
    Raw raw(path_);
    for (const char* id : {"a", "b"}) {
      raw.exec(old_run_insert(id, R"({"phi":0.7})"));
      v1->link_run(study, id);
    }
    old_store_result(raw, "a", 0.008, 100, 12.5, 1000.0);
    old_store_result(raw, "b", 0.010, 200, 13.5, 1001.0);
    EXPECT_THROW(v1->refresh_points(study), StoreError);  // no state_points table at v1
  }
  {
    Raw raw(path_);
    EXPECT_EQ(raw.text("PRAGMA user_version"), "1");
    EXPECT_EQ(raw.text("SELECT name FROM sqlite_master WHERE name = 'state_points'"), "");
  }
  auto store = Store::open(path_);
  EXPECT_EQ(store->schema_version(), kSchemaVersion);  // v1 -> v2 -> ... in order
  const auto study = store->study_id("fig5");
  ASSERT_TRUE(study);
  EXPECT_EQ(store->study_names(), std::vector<std::string>{"fig5"});
  ASSERT_EQ(store->runs(*study).size(), 2u);
  EXPECT_EQ(store->runs(*study)[0].point_json, R"({"phi":0.7})");  // v4 copied it to the link
  const auto a = store->run("a");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->state, RunState::kDone);
  EXPECT_EQ(a->last_checkpoint_step, 100);
  EXPECT_EQ(a->wall_seconds, 12.5);
  const auto res = store->result("b");
  ASSERT_TRUE(res && res->F_s);
  EXPECT_EQ(res->F_s->estimate, 0.010);
  store->refresh_points(*study);
  const auto points = store->points(*study);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].n_Fs, 2);
  EXPECT_NEAR(points[0].Fs_mean, 0.009, 1e-15);
}

// Schema v6 drops runs.dir, which nothing read (a run's folder is the store's folder /
// run_id): a v5 store whose runs carry a dir opens at v6 with the rest of them intact, and
// takes new runs in the new layout.
TEST_F(StoreTest, MigratesVersion5DroppingRunsDir) {
  const std::string point = R"({"model.phi":0.7})";
  {
    auto v5 = Store::create_at_version(path_, 5);
    const auto study = v5->upsert_study("fig3", "{}");
    Raw raw(path_);
    raw.exec(old_run_insert("a", point));
    v5->link_run(study, "a", point);
    // Today's mark_running writes v7's job column: the v5 driver's write, by hand.
    raw.exec(
        "UPDATE runs SET state = 'running', attempts = 1, host = 'node', pid = 42, "
        "started_at = 100.5 WHERE run_id = 'a'");
    old_store_result(raw, "a", 0.009, 300, 12.5, 1000.0);
    BisectionChain c;
    c.chain = "c1";
    c.point_json = point;
    c.state_point = {0.7, 0.01, 18};
    c.low = 0.008;
    c.high = 0.01;
    c.state = ChainState::kClosed;
    v5->upsert_chain(study, c);
    v5->add_trial(study, "c1", {"a", 0.009, 0});
    EXPECT_EQ(raw.text("SELECT dir FROM runs WHERE run_id = 'a'"), "/old/place/runs/a");
  }
  auto store = Store::open(path_);
  EXPECT_EQ(store->schema_version(), kSchemaVersion);
  Raw raw(path_);
  EXPECT_EQ(raw.text("SELECT COUNT(*) FROM pragma_table_info('runs') WHERE name = 'dir'"), "0");
  EXPECT_EQ(raw.text("PRAGMA foreign_key_check"), "");  // the links, results, trials still hold
  const auto study = *store->study_id("fig3");
  const auto runs = store->runs(study);
  ASSERT_EQ(runs.size(), 1u);
  const RunRecord& a = runs[0];
  EXPECT_EQ(a.run_id, "a");
  EXPECT_EQ(a.spec_json, R"({"id":"a"})");
  EXPECT_EQ(a.point_json, point);
  EXPECT_EQ(a.state_point, (StatePoint{0.7, 0.01, 18}));
  EXPECT_EQ(a.cost, 10);
  EXPECT_EQ(a.state, RunState::kDone);
  EXPECT_EQ(a.attempts, 1);
  EXPECT_EQ(a.host, "node");
  EXPECT_EQ(a.last_checkpoint_step, 300);
  EXPECT_EQ(a.wall_seconds, 12.5);
  EXPECT_EQ(a.finished_at, 1000.0);
  EXPECT_EQ(store->result("a")->F_s->estimate, 0.009);
  EXPECT_EQ(store->result("a")->outcome, "fluid");  // v8: format 1's "done" of a fixed run
  ASSERT_EQ(store->trials(study, "c1").size(), 1u);
  store->refresh_points(study);
  ASSERT_EQ(store->points(study).size(), 1u);
  EXPECT_EQ(store->points(study)[0].n_Fs, 2);  // the run's ramp and the closed chain
  ASSERT_TRUE(store->insert_run(make_run("b", 5, point)));
  EXPECT_EQ(store->run("b")->spec_json, R"({"id":"b"})");
}

TEST_F(StoreTest, RefusesNewerSchemaAndLeavesFileAlone) {
  {
    Raw raw(path_);
    raw.exec("CREATE TABLE future (x); PRAGMA user_version = 99");
  }
  try {
    Store::open(path_);
    FAIL() << "a schema-99 database was opened";
  } catch (const StoreError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path_), std::string::npos) << msg;
    EXPECT_NE(msg.find("newer"), std::string::npos) << msg;
    EXPECT_NE(msg.find("99"), std::string::npos) << msg;
  }
  Raw raw(path_);
  EXPECT_EQ(raw.text("PRAGMA user_version"), "99");
  EXPECT_EQ(raw.text("PRAGMA journal_mode"), "delete");  // not switched to WAL
}

TEST_F(StoreTest, RefusesAFileThatIsNotADatabase) {
  std::ofstream(path_) << "this is not an SQLite database, not even close to one......\n";
  try {
    Store::open(path_);
    FAIL() << "a text file was opened as a store";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find(path_), std::string::npos) << e.what();
  }
}

// Schema v7 records where runs execute: a run's batch job, a study's backend and its options.
// A v6 store opens with every study on the local backend and no run in a job; the job of a
// start is kept after the run ends (it names the allocation whose log tells the rest).
TEST_F(StoreTest, MigratesVersion6ToBackendsAndJobs) {
  const std::string point = R"({"model.phi":0.7})";
  {
    auto v6 = Store::create_at_version(path_, 6);
    const auto study = v6->upsert_study("fig3", "{}");
    Raw raw(path_);  // today's insert_run writes v7's job column: v6's insert, by hand
    raw.exec(
        "INSERT INTO runs (run_id, spec, point, cost, state) VALUES ('a', '{}', "
        "'{\"model.phi\":0.7}', 5, 'pending')");
    v6->link_run(study, "a", point);
  }
  auto store = Store::open(path_);
  EXPECT_EQ(store->schema_version(), kSchemaVersion);
  const auto study = *store->study_id("fig3");
  EXPECT_EQ(store->study_backend(study), (std::pair<std::string, std::string>{"local", "{}"}));
  EXPECT_EQ(store->run("a")->job, "");
  store->set_study_backend(study, "slurm", R"({"time":"30"})");
  EXPECT_EQ(store->study_backend(study),
            (std::pair<std::string, std::string>{"slurm", R"({"time":"30"})"}));
  EXPECT_THROW(store->set_study_backend(study + 1, "slurm", "{}"), StoreError);
  store->mark_running("a", "slurm", 0, 10, "1234_5");
  RunRecord a = *store->run("a");
  EXPECT_EQ(a.job, "1234_5");
  EXPECT_EQ(a.pid, 0);
  EXPECT_EQ(a.state, RunState::kRunning);
  store->mark_state("a", RunState::kInterrupted, "Slurm job 1234_5 ended TIMEOUT", 0, 0, 0, 20);
  EXPECT_EQ(store->run("a")->job, "1234_5");
  Raw raw(path_);
  EXPECT_EQ(raw.text("SELECT pid IS NULL FROM runs WHERE run_id = 'a'"), "1");
}

// Version 8: a run's cores, its last stage's length and its seed come from the stored spec, a
// result's outcome from the stored result.json's final_state (format 1), else from its status
// ("done" meant fluid for a fixed-force run).
TEST_F(StoreTest, MigratesVersion7ToThreadsTrialLengthsAndOutcomes) {
  {
    auto v7 = Store::create_at_version(path_, 7);
    Raw raw(path_);  // v7's columns, by hand
    const auto run = [&](const std::string& id, const std::string& spec) {
      raw.exec("INSERT INTO runs (run_id, spec, point, cost, state) VALUES ('" + id + "', '" +
               spec + "', '{}', 5, 'done')");
    };
    run("trial", R"({"forcing":{"schedule":[{"schedule":"fixed","duration":1000}]}})");
    run("wide", R"({"numerics":{"threads":2},"preparation":{"seed":9},"forcing":{"schedule":[{"schedule":"ramp"}]}})");
    run("ramp", R"({"forcing":{"schedule":[{"schedule":"ramp"}]}})");
    run("odd", "not JSON");
    const auto result = [&](const std::string& id, const std::string& status,
                            const std::string& json) {
      raw.exec("INSERT INTO results (run_id, status, result_json) VALUES ('" + id + "', '" +
               status + "', '" + json + "')");
    };
    result("trial", "done", R"({"status":"done","final_state":"fluid"})");
    result("wide", "done", R"({"status":"done","final_state":"arrested"})");
    result("ramp", "undetermined", "{}");
    result("odd", "done", "not JSON");
  }
  auto store = Store::open(path_);
  EXPECT_EQ(store->schema_version(), kSchemaVersion);
  EXPECT_EQ(store->run("trial")->threads, 1);
  EXPECT_EQ(store->run("wide")->threads, 2);
  EXPECT_EQ(store->run("odd")->threads, 1);
  EXPECT_EQ(store->run("wide")->seed, 9);
  EXPECT_EQ(store->run("trial")->seed, 0);
  EXPECT_EQ(store->run("trial")->final_stage_duration, 1000.0);
  EXPECT_EQ(store->run("ramp")->final_stage_duration, 0.0);
  EXPECT_EQ(store->result("trial")->outcome, "fluid");
  EXPECT_EQ(store->result("wide")->outcome, "arrested");  // a ramp's "done", its last verdict
  EXPECT_EQ(store->result("ramp")->outcome, "undetermined");
  EXPECT_EQ(store->result("odd")->outcome, "fluid");
  // Version 9: the history starts empty (earlier attempts were only counted).
  EXPECT_TRUE(store->attempts("trial").empty());
  // Version 10: results ingested before carry no stamp (a report verifies them in full).
  EXPECT_EQ(store->result("trial")->files_stamp, "");
}

}  // namespace
}  // namespace wetstore
