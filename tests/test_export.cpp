// `wetsim export` and `wetsweep export`, each format read back by the real tool (ASE,
// MDAnalysis, VTK's reader, in tests/export_check.py) and compared with run.h5; frames by index
// and by time; a missing or damaged run.h5 is named and nothing partial is left.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "shell.h"
#include "temp_dir.h"
#include "tiny_study.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::read_file;
using wetsim::testing::sh;

const std::string kSim = WETSIM_EXE;
const std::string kSweep = WETSWEEP_EXE;

int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// One run at L = 12 (about 128 disks, bridges forming and breaking) with a snapshot every
// 10 tau: 13 frames. Made once for the whole file.
class Export : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = wetsim::testing::fresh_test_dir("export_test", "run");
    const json spec = {{"model", {{"L", 12}, {"phi", 0.72}}},
                       {"preparation", {{"inflation_time", 5}}},
                       {"output", {{"snapshot_every", 10}, {"series_every", 5}}},
                       {"forcing",
                        {{"schedule", "ramp"}, {"start", 0.03}, {"stop", 0.01}, {"step", 0.01},
                         {"hold", 40}, {"initial_hold", 40}}}};
    std::ofstream(dir_ + "/spec.json") << spec.dump();
    run_ = sh(kSim + " run " + dir_ + "/spec.json --out " + dir_ + "/run --quiet");
  }
  void SetUp() override { ASSERT_EQ(run_.rc, 0) << run_.output; }
  static std::string dir_;
  static Outcome run_;
};
std::string Export::dir_;
Outcome Export::run_;

TEST_F(Export, EveryFormatIsReadBackByItsToolEqualToRunH5) {
  const std::string out = dir_ + "/all";
  Outcome o = sh(kSim + " export " + dir_ + "/run --format all --out " + out);
  ASSERT_EQ(o.rc, 0) << o.output;
  // Frames every 10 tau (snapshot_every): the dt that makes MDAnalysis's ts.time tau is said
  // (export_check.py checks it does).
  EXPECT_NE(o.output.find("MDAnalysis: Universe(\"packing.dump\", format=\"LAMMPSDUMP\", dt=10)"),
            std::string::npos)
      << o.output;
  const int frames = count_of(read_file(out + "/packing.xyz"), "Lattice=");
  ASSERT_GE(frames, 10);
  std::string list;
  for (int i = 0; i < frames; ++i) {
    if (i > 0) list += ",";
    list += std::to_string(i);
  }
  o = sh("/usr/bin/python3 " TEST_SOURCE_DIR "/export_check.py " + dir_ + "/run " + out + " " +
         list);
  EXPECT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("ASE"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("MDAnalysis"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("bridges as lines"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("export_check:"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find(" 0 bridges as lines"), std::string::npos) << "no bridge drawn\n"
                                                                      << o.output;
}

TEST_F(Export, FramesAreChosenByIndexOrByTime) {
  Outcome o = sh(kSim + " export " + dir_ + "/run --format all --frames 2:8:3 --out " + dir_ +
                 "/some");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("2 frame(s)"), std::string::npos) << o.output;
  o = sh("/usr/bin/python3 " TEST_SOURCE_DIR "/export_check.py " + dir_ + "/run " + dir_ +
         "/some 2,5");
  EXPECT_EQ(o.rc, 0) << o.output;
  // Frames 0, 1, 2 are at t = 0, 10, 20 (snapshot_every 10): the time range [5, 20] holds 1, 2.
  o = sh(kSim + " export " + dir_ + "/run --format vtk --time 5:20 --out " + dir_ + "/timed");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(count_of(read_file(dir_ + "/timed/packing.pvd"), "<DataSet "), 2);
  EXPECT_TRUE(fs::exists(dir_ + "/timed/packing/frame_000001.vtu"));
  EXPECT_TRUE(fs::exists(dir_ + "/timed/packing/frame_000002.vtu"));
  EXPECT_TRUE(fs::exists(dir_ + "/timed/series.csv"));  // the time series comes with every export
  EXPECT_FALSE(fs::exists(dir_ + "/timed/packing.xyz"));
  // Selections that name no frame are refused by name.
  o = sh(kSim + " export " + dir_ + "/run --format xyz --frames 99 --out " + dir_ + "/none");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.output.find("--frames 99: no such frame (the run has"), std::string::npos) << o.output;
  o = sh(kSim + " export " + dir_ + "/run --format xyz --time 1e6: --out " + dir_ + "/none");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.output.find("--time 1e6:: names no frame"), std::string::npos) << o.output;
  o = sh(kSim + " export " + dir_ + "/run --format xyz --frames a:b --out " + dir_ + "/none");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.output.find("'a' is not an integer"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(dir_ + "/none"));
}

TEST_F(Export, AMissingOrDamagedRunFileIsNamedAndNothingPartialIsLeft) {
  const std::string copy = dir_ + "/damaged";
  fs::create_directories(copy);
  Outcome o = sh(kSim + " export " + copy + " --format xyz");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.output.find(copy + "/run.h5: no such file"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(copy + "/export"));
  // A good export of it first; then its run.h5 damaged: the old export stays, nothing new.
  fs::copy_file(dir_ + "/run/run.h5", copy + "/run.h5");
  ASSERT_EQ(sh(kSim + " export " + copy + " --format lammps").rc, 0);
  const std::string before = read_file(copy + "/export/packing.dump");
  {
    std::fstream f(copy + "/run.h5", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(copy + "/run.h5") / 2));
    const std::string junk(4096, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  o = sh(kSim + " export " + copy + " --format all");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find(copy + "/run.h5"), std::string::npos) << o.output;
  EXPECT_EQ(read_file(copy + "/export/packing.dump"), before);
  EXPECT_FALSE(fs::exists(copy + "/export/packing.xyz"));
  for (const auto& e : fs::directory_iterator(copy)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
}

// wetsweep export RUN: a run of a store, by its id's first digits, through wetsim export.
TEST(ExportFromStore, ARunOfAStoreIsExportedByItsId) {
  const std::string dir = wetsim::testing::fresh_test_dir("export_test", "store");
  json study = wetsim::testing::tiny_ramp_study("exp", 2);
  study["base"]["output"] = {{"snapshot_every", 2}};
  study["axes"] = {{"preparation.seed", {1}}};
  std::ofstream(dir + "/exp.json") << study.dump();
  const std::string s = kSweep + " --db " + dir + "/store/w.sqlite ";
  ASSERT_EQ(sh(s + "launch " + dir + "/exp.json").rc, 0);
  const json runs = json::parse(sh(s + "results exp --runs-table --json").output);
  ASSERT_EQ(runs.size(), 1u);
  const std::string id = runs[0]["run_id"];
  Outcome o = sh(s + "export " + id.substr(0, 6) + " --format xyz --out " + dir + "/x");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_GE(count_of(read_file(dir + "/x/packing.xyz"), "Lattice="), 1);
  o = sh(s + "export ffffffffff --format xyz");
  EXPECT_EQ(o.rc, 2);
  EXPECT_NE(o.output.find("ffffffffff"), std::string::npos) << o.output;
}

}  // namespace
