// The session's bookkeeping of worker ends, on an executor whose ends are scripted (as a
// cluster's would come back): a task the cluster cancelled while it waited "exits" 0 but is
// started again, not ingested; an end of which no record is left resumes from the checkpoint,
// and counts against max_attempts only when no newer checkpoint was written.
#include <gtest/gtest.h>

#include <deque>
#include <filesystem>
#include <fstream>
#include <thread>

#include "contract/checkpoint_header.h"
#include "driver/backoff.h"
#include "driver/ingest.h"
#include "driver/progress_view.h"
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
  int room = 1000;              // what the queue's limits take
  std::string refuse;           // start() takes one run, then is refused with this (passes)
  std::string fail;             // start() takes one run, then refuses for good with this
  std::string queue_down;       // poll(), room() and reattach() throw this
  int starts = 0;               // calls of start()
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
  int room() override {
    if (!s_.queue_down.empty()) throw ExecutorError(s_.queue_down);
    return s_.room;
  }
  std::string room_limit() const override { return "MaxJobCount 3"; }
  Started start(const std::vector<WorkerStart>& batch) override {
    ++s_.starts;
    Started started;
    for (const WorkerStart& w : batch) {
      if (!started.places.empty() && !(s_.refuse.empty() && s_.fail.empty())) {
        (s_.refuse.empty() ? started.error : started.refused) = s_.refuse + s_.fail;
        break;
      }
      s_.started.push_back(w);
      started.places.push_back(
          {w.run_id, "slurm", 0, "8_" + std::to_string(s_.started.size() - 1)});
    }
    return started;
  }
  std::vector<WorkerEnd> poll() override {
    if (!s_.queue_down.empty()) throw ExecutorError(s_.queue_down);
    if (s_.polls.empty()) return {};
    auto ends = s_.polls.front();
    s_.polls.pop_front();
    return ends;
  }
  std::vector<WorkerPlace> reattach(const std::vector<wetstore::RunRecord>& running) override {
    if (!s_.queue_down.empty()) throw ExecutorError(s_.queue_down);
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
  int one_pass(Store& store, std::int64_t id, Script& script, double backoff_first = 30,
               double backoff_max = 900) {
    DriverOptions opt;
    opt.db = path_;
    opt.wetsim = "/bin/true";
    opt.backoff_first_seconds = backoff_first;
    opt.backoff_max_seconds = backoff_max;
    return run_session(store, opt, {id}, 3, {}, std::make_unique<ScriptedExecutor>(script), true);
  }
  // A study of `n` pending runs p0, p1, ...
  std::int64_t study_with_pending_runs(Store& store, int n) {
    const auto id = store.upsert_study("s", R"({"name":"s"})");
    for (int k = 0; k < n; ++k) {
      EXPECT_TRUE(store.insert_run(wetstore::testing::make_run("p" + std::to_string(k), 5)));
      store.link_run(id, "p" + std::to_string(k));
    }
    return id;
  }
  fs::path run_dir() const { return fs::path(path_ + wetstore::kRunsFolderSuffix) / "r"; }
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

// sbatch refused after the first array: that one is booked, the rest stay pending, and the
// driver asks again only after the back-off, which doubles with each refusal in a row up to
// its cap, and is cleared when the batch system takes jobs again.
TEST_F(SessionTest, ARefusedSubmissionBacksOffExponentiallyAndFailsNothing) {
  auto store = Store::open(path_);
  const auto id = study_with_pending_runs(*store, 4);
  Script script;
  script.refuse = "sbatch exited 1: QOSMaxSubmitJobPerUserLimit";
  const double before = now_unix();
  EXPECT_EQ(one_pass(*store, id, script, 0.2, 0.5), kSessionInProgress);
  EXPECT_EQ(script.started.size(), 1u);
  auto counts = store->counts(id);
  EXPECT_EQ(counts[RunState::kRunning], 1);
  EXPECT_EQ(counts[RunState::kPending], 3);
  EXPECT_EQ(counts[RunState::kFailed], 0);
  auto b = read_backoff(*store, BackoffFrom::kSubmit);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->refusals, 1);
  EXPECT_EQ(b->reason, script.refuse);
  EXPECT_NEAR(b->next_try - before, 0.2, 0.15);
  EXPECT_NE(describe_waits(*store, now_unix()).find("Slurm refused submissions 1 time in a row"),
            std::string::npos);
  // Within the back-off: nothing is asked of sbatch.
  EXPECT_EQ(one_pass(*store, id, script, 0.2, 0.5), kSessionInProgress);
  EXPECT_EQ(script.starts, 1);
  // After it: asked again, refused again: 0.4 s; then 0.5 s (the cap), not 0.8.
  for (const double delay : {0.4, 0.5}) {
    std::this_thread::sleep_for(std::chrono::duration<double>(b->next_try - now_unix() + 0.02));
    const double t = now_unix();
    one_pass(*store, id, script, 0.2, 0.5);
    b = read_backoff(*store, BackoffFrom::kSubmit);
    ASSERT_TRUE(b);
    EXPECT_NEAR(b->next_try - t, delay, 0.1);
  }
  EXPECT_EQ(b->refusals, 3);
  EXPECT_EQ(store->counts(id)[RunState::kRunning], 3);  // one more each time it was asked
  // The queue takes jobs again: the last run is submitted and the back-off is gone.
  script.refuse.clear();
  std::this_thread::sleep_for(std::chrono::duration<double>(b->next_try - now_unix() + 0.02));
  one_pass(*store, id, script, 0.2, 0.5);
  EXPECT_EQ(store->counts(id)[RunState::kRunning], 4);
  EXPECT_FALSE(read_backoff(*store, BackoffFrom::kSubmit));
  EXPECT_EQ(describe_waits(*store, now_unix()), "");
}

// The queue's limits leave room for two: two are submitted, and the store says why the rest
// wait; a refusal that would come again books what was submitted, then stops the driver.
TEST_F(SessionTest, QueueLimitsHoldRunsBackAndAHardRefusalStopsAfterBookingTheSubmitted) {
  auto store = Store::open(path_);
  const auto id = study_with_pending_runs(*store, 5);
  Script script;
  script.room = 2;
  EXPECT_EQ(one_pass(*store, id, script), kSessionInProgress);
  EXPECT_EQ(script.started.size(), 2u);
  EXPECT_EQ(read_held(*store), "3 runs wait for room in the queue: MaxJobCount 3");
  EXPECT_NE(describe_waits(*store, now_unix()).find("held back: 3 runs wait"), std::string::npos);
  script.room = 1000;
  script.fail = "Invalid partition name specified";
  EXPECT_THROW(one_pass(*store, id, script), ExecutorError);
  EXPECT_EQ(store->counts(id)[RunState::kRunning], 3);
  EXPECT_EQ(store->counts(id)[RunState::kPending], 2);
  EXPECT_EQ(read_held(*store), "");
}

// squeue does not answer: nothing is booked or submitted, the jobs go on, and the next look
// comes after the back-off; when the queue answers again, the ends are booked.
TEST_F(SessionTest, AnUnreadableQueueIsLookedAtAgainAfterTheBackOff) {
  auto store = Store::open(path_);
  const auto id = study_with_running_run(*store, 1);
  Script script;
  script.queue_down = "squeue exited 1: Unable to contact slurm controller (connect failure)";
  EXPECT_EQ(one_pass(*store, id, script, 0.3), kSessionInProgress);
  EXPECT_EQ(store->run("r")->state, RunState::kRunning);
  auto b = read_backoff(*store, BackoffFrom::kQueue);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->reason, script.queue_down);
  script.queue_down.clear();
  WorkerEnd end;
  end.run_id = "r";
  end.job = "7_0";
  end.code = 75;
  script.polls.push_back({end});
  EXPECT_EQ(one_pass(*store, id, script, 0.3), kSessionInProgress);  // within the back-off
  EXPECT_EQ(store->run("r")->job, "7_0");
  EXPECT_EQ(script.polls.size(), 1u);  // not polled
  std::this_thread::sleep_for(std::chrono::duration<double>(b->next_try - now_unix() + 0.02));
  EXPECT_EQ(one_pass(*store, id, script, 0.3), kSessionInProgress);
  EXPECT_TRUE(script.polls.empty());
  EXPECT_EQ(store->run("r")->job, "8_0");  // booked as interrupted, and submitted again
  EXPECT_FALSE(read_backoff(*store, BackoffFrom::kQueue));
}

// The driver's study-wide share weighs runs by their cost: 20 runs of cost 1 done and one of
// cost 80 half done is (20 + 40) / 100 of the work, not 20.5 / 21 of the runs; with no cost
// known it falls back to counting runs.
using WorkShareTest = wetstore::testing::StoreTest;
TEST_F(WorkShareTest, TheStudyWideShareWeighsEachRunByItsCost) {
  auto store = Store::open(path_);
  const auto study = store->upsert_study("s", "{}");
  for (int i = 0; i < 20; ++i) {
    const std::string id = wetstore::testing::numbered("small", i);
    store->insert_run(wetstore::testing::make_run(id, 1));
    store->link_run(study, id);
    store->mark_running(id, "h", 1, 1);
    store->mark_state(id, RunState::kDone, "", 0, 10, 1, 2);
  }
  store->insert_run(wetstore::testing::make_run("big", 80));
  store->link_run(study, "big");
  store->mark_running("big", "h", 1, 1);
  const auto cost = store->costs(study);
  EXPECT_EQ(cost.at(RunState::kDone), 20);
  EXPECT_EQ(cost.at(RunState::kRunning), 80);
  EXPECT_DOUBLE_EQ(work_share(cost, store->counts(study), {{80, 0.5}}), 0.6);
  EXPECT_DOUBLE_EQ(work_share({}, {{RunState::kDone, 3}, {RunState::kPending, 1}}, {{0, 0.5}}),
                   3.5 / 4);
}

}  // namespace
}  // namespace wetsweep
