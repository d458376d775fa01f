// The session's bookkeeping of worker ends, on an executor whose ends are scripted (as a
// cluster's would come back): a task the cluster cancelled while it waited "exits" 0 but is
// started again, not ingested; an end of which no record is left resumes from the checkpoint,
// and counts against max_attempts only when no newer checkpoint was written.
#include <gtest/gtest.h>

#include <deque>
#include <filesystem>
#include <fstream>

#include "contract/checkpoint_header.h"
#include "driver/session.h"
#include "store_fixture.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using wetstore::RunState;
using wetstore::Store;

struct Script {
  std::vector<WorkerStart> started;
  std::deque<std::vector<WorkerEnd>> polls;  // what successive polls return
};

// Like the Slurm executor: its workers outlive the driver and are taken up again by job.
class ScriptedExecutor final : public Executor {
 public:
  explicit ScriptedExecutor(Script& s) : s_(s) {}
  int capacity() const override { return 1000; }
  int free_slots() const override { return 1000; }
  std::string describe() const override { return "scripted"; }
  bool outlives_driver() const override { return true; }
  void stop_all() override {}
  std::vector<WorkerPlace> start(const std::vector<WorkerStart>& batch) override {
    std::vector<WorkerPlace> places;
    for (const WorkerStart& w : batch) {
      s_.started.push_back(w);
      places.push_back({w.run_id, "slurm", 0, "8_" + std::to_string(s_.started.size() - 1)});
    }
    return places;
  }
  std::vector<WorkerEnd> poll() override {
    if (s_.polls.empty()) return {};
    auto ends = s_.polls.front();
    s_.polls.pop_front();
    return ends;
  }
  std::vector<WorkerPlace> reattach(const std::vector<wetstore::RunRecord>& running) override {
    std::vector<WorkerPlace> places;
    for (const auto& r : running) places.push_back({r.run_id, "slurm", 0, r.job});
    return places;
  }

 private:
  Script& s_;
};

class SessionTest : public wetstore::testing::StoreTest {
 protected:
  // One study with run "r", submitted `attempts` times, its latest job 7_0 still running.
  std::int64_t study_with_running_run(Store& store, int attempts) {
    const auto id = store.upsert_study("s", R"({"name":"s"})");
    EXPECT_TRUE(store.insert_run(wetstore::testing::make_run("r", 5)));
    store.link_run(id, "r");
    for (int k = 0; k < attempts; ++k) store.mark_running("r", "slurm", 0, 10.0 + k, "7_0");
    return id;
  }
  int one_pass(Store& store, std::int64_t id, Script& script) {
    DriverOptions opt;
    opt.db = path_;
    opt.wetsim = "/bin/true";
    return run_session(store, opt, {id}, 3, {}, std::make_unique<ScriptedExecutor>(script), true);
  }
  fs::path run_dir() const { return fs::path(path_).parent_path() / "r"; }
};

TEST_F(SessionTest, ATaskCancelledWhileQueuedIsStartedAgainNotIngested) {
  auto store = Store::open(path_);
  const auto id = study_with_running_run(*store, 1);
  Script script;
  WorkerEnd end;
  end.run_id = "r";
  end.job = "7_0";
  end.cluster_end = "CANCELLED";
  end.code = 0;  // what Slurm reports for a task cancelled before it started
  script.polls.push_back({end});
  EXPECT_EQ(one_pass(*store, id, script), kSessionInProgress);
  ASSERT_EQ(script.started.size(), 1u);
  EXPECT_FALSE(script.started[0].resume_now);  // no checkpoint: a fresh start
  const auto r = *store->run("r");
  EXPECT_EQ(r.state, RunState::kRunning);
  EXPECT_EQ(r.attempts, 2);
  EXPECT_EQ(r.job, "8_0");
  EXPECT_EQ(r.error, "Slurm job 7_0 ended CANCELLED");
}

TEST_F(SessionTest, AnEndWithNoRecordCountsOnlyWithoutANewerCheckpoint) {
  auto store = Store::open(path_);
  const auto id = study_with_running_run(*store, 3);  // max_attempts reached
  WorkerEnd lost;
  lost.run_id = "r";
  lost.job = "7_0";
  lost.lost = true;
  // A newer checkpoint (step 500): the run made progress, so it goes on.
  fs::create_directories(run_dir());
  wetcontract::CheckpointHeader h;
  h.step = 500;
  const auto bytes = wetcontract::encode_checkpoint_header(h);
  std::ofstream(run_dir() / "checkpoint.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  Script script;
  script.polls.push_back({lost});
  EXPECT_EQ(one_pass(*store, id, script), kSessionInProgress);
  ASSERT_EQ(script.started.size(), 1u);
  EXPECT_TRUE(script.started[0].resume_now);
  EXPECT_EQ(store->run("r")->state, RunState::kRunning);
  EXPECT_EQ(store->run("r")->last_checkpoint_step, 500);
  // Its next job ends with no record again and no newer checkpoint: it has had its attempts.
  lost.job = "8_0";
  Script again;
  again.polls.push_back({lost});
  EXPECT_EQ(one_pass(*store, id, again), 1);  // a run failed, none left
  EXPECT_TRUE(again.started.empty());
  const auto r = *store->run("r");
  EXPECT_EQ(r.state, RunState::kFailed);
  EXPECT_EQ(r.error,
            "no record of how job 8_0 ended, and no newer checkpoint after 4 attempts "
            "(max_attempts 3)");
}

}  // namespace
}  // namespace wetsweep
