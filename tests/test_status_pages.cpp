// `status` scales with a study's size: by default a summary and the runs that need a look
// (running, interrupted, failed), at most 20 lines with how many more; `--runs` pages through
// every unfinished run, pending ones too, 100 per page, and says where the next page starts.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "report/build_provenance.h"
#include "report/reports.h"
#include "store_fixture.h"

namespace wetstore {
namespace {

using namespace wetstore::testing;

int lines_with(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_F(StoreTest, StatusIsASummaryAndPagesThroughTheRuns) {
  {
    auto store = Store::open(path_);
    const auto study = store->upsert_study("big", R"({"measurement": "F_s"})");
    store->transaction([&] {
      for (int i = 0; i < 250; ++i) {
        RunRecord r = make_run(numbered("run", 1000 + i), 10);
        r.seed = i;
        store->insert_run(r);
        store->link_run(study, r.run_id);
      }
    });
    for (int i = 0; i < 30; ++i) {  // 30 interrupted runs among 220 pending
      store->mark_running(numbered("run", 1000 + i), "h", 0, 1.0);
      store->mark_state(numbered("run", 1000 + i), RunState::kInterrupted, "stopped", 75, 500, 1,
                        2.0);
    }
  }
  std::ostringstream summary;
  ASSERT_EQ(wetsweep::print_status(path_, std::string("big"), {2, false, 1}, summary), 0);
  const std::string s = summary.str();
  EXPECT_NE(s.find("study big: pending 220, running 0, interrupted 30, done 0, failed 0"),
            std::string::npos)
      << s;
  EXPECT_EQ(lines_with(s, " interrupted, attempts 1"), 20) << s;
  EXPECT_EQ(lines_with(s, " pending, attempts"), 0) << s;
  EXPECT_NE(s.find("... 10 more; wetsweep status big --runs --page 1 lists the next 100"),
            std::string::npos)
      << s;
  std::ostringstream page1, page3, page4;
  wetsweep::print_status(path_, std::string("big"), {2, true, 1}, page1);
  EXPECT_EQ(lines_with(page1.str(), ", attempts "), 100);
  EXPECT_NE(page1.str().find("... 150 more; wetsweep status big --runs --page 2"),
            std::string::npos)
      << page1.str();
  wetsweep::print_status(path_, std::string("big"), {2, true, 3}, page3);
  EXPECT_EQ(lines_with(page3.str(), ", attempts "), 50);
  EXPECT_EQ(page3.str().find("more;"), std::string::npos);
  wetsweep::print_status(path_, std::string("big"), {2, true, 4}, page4);
  EXPECT_NE(page4.str().find("page 4 is past the last unfinished run"), std::string::npos);
}

// A run that runs again after an interrupted attempt keeps that attempt's note in the store;
// status says it is the previous attempt's, not what the run is doing now.
TEST_F(StoreTest, ARunningRunsStoredNoteIsCalledThePreviousAttempts) {
  {
    auto store = Store::open(path_);
    const auto study = store->upsert_study("again", R"({"measurement": "F_s"})");
    RunRecord r = make_run("run_again", 10);
    store->insert_run(r);
    store->link_run(study, r.run_id);
    store->mark_running(r.run_id, "h", 0, 1.0);
    store->mark_state(r.run_id, RunState::kInterrupted, "its driver stopped without it", 0, 500, 1,
                      2.0);
    store->mark_running(r.run_id, "h", 0, 1.0);
  }
  std::ostringstream out;
  ASSERT_EQ(wetsweep::print_status(path_, std::string("again"), {2, false, 1}, out), 0);
  const std::string s = out.str();
  EXPECT_NE(s.find("running, attempts 2"), std::string::npos) << s;
  EXPECT_NE(s.find("previous attempt: its driver stopped without it"), std::string::npos) << s;
}

// A study whose runs come from more than one build says so, with how many runs each made and
// those with none recorded counted apart; one build says nothing.
TEST(BuildsNote, NamesEachBuildAndItsRunsAndSaysNothingForOne) {
  wetcontract::BuildRecord a{"1.0.0", "aaaaaaaaaaaa", "Release", "GNU 12.2.0", "-O3 -DNDEBUG",
                             "half", "node1"};
  wetcontract::BuildRecord b = a;
  b.commit = "bbbbbbbbbbbb";
  wetcontract::BuildRecord a_elsewhere = a;  // the same build on another host and kernel
  a_elsewhere.host = "node2";
  a_elsewhere.pair_kernel = "full-avx2";
  EXPECT_EQ(wetsweep::builds_note({a, a_elsewhere, a}), "");
  EXPECT_EQ(wetsweep::builds_note({a, b, a, std::nullopt}),
            "the 4 runs were made by 3 builds: wetsim 1.0.0 aaaaaaaaaaaa (Release, GNU 12.2.0, -O3 "
            "-DNDEBUG) (2 runs); wetsim 1.0.0 bbbbbbbbbbbb (Release, GNU 12.2.0, -O3 -DNDEBUG) (1 "
            "run); a build not recorded (1 run, written before builds were recorded)");
  EXPECT_EQ(wetsweep::build_cell(a_elsewhere), "aaaaaaaaaaaa full-avx2");
  EXPECT_EQ(wetsweep::parse_build(wetcontract::write_document(b).dump())->commit, b.commit);
  EXPECT_FALSE(wetsweep::parse_build("{\"commit\": 3}"));
}

}  // namespace
}  // namespace wetstore
