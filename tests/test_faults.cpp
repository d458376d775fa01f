// The fault campaign's disk, folder and corruption cases (issue 12), as a user meets them:
// a full disk (a small tmpfs) during a checkpoint, during run.h5 writes and during a store
// transaction; read-only folders; a missing wetsim; corrupted run files and store. Each gets a
// message that names the file and the reason, a non-zero exit and nothing lost: after the
// cause is gone, the work finishes bit for bit as if nothing had happened. These tests mount
// tmpfs file systems, so they need root (as CI has); a failed mount fails the test.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "shell.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::sh;

const std::string kSim = WETSIM_EXE;
const std::string kSweep = WETSWEEP_EXE;

std::string fresh(const std::string& name) {
  return wetsim::testing::fresh_test_dir("faults", name);
}

// A tmpfs of `size` mounted at `dir` for the test's life.
struct SmallDisk {
  SmallDisk(std::string d, const std::string& size) : dir(std::move(d)) {
    fs::create_directories(dir);
    const Outcome o = sh("mount -t tmpfs -o size=" + size + " tmpfs " + dir);
    EXPECT_EQ(o.rc, 0) << "cannot mount a tmpfs (these tests need root): " << o.output;
    mounted = o.rc == 0;
  }
  ~SmallDisk() {
    if (mounted) sh("umount -l " + dir);
  }
  // Fills what is left (again: a failed write may have freed some); free_space() empties it.
  void fill() {
    sh("dd if=/dev/zero of=" + dir + "/filler" + std::to_string(++fillers) + " bs=4k 2>/dev/null");
  }
  void free_space() {
    for (; fillers > 0; --fillers) fs::remove(dir + "/filler" + std::to_string(fillers));
  }
  int fillers = 0;
  void read_only(bool ro) {
    ASSERT_EQ(sh(std::string("mount -o remount,") + (ro ? "ro " : "rw ") + dir).rc, 0);
  }
  std::string dir;
  bool mounted = false;
};

// A run of about 2 s at L = 12 with a snapshot every tau (run.h5 grows), checkpoints often.
json small_run() {
  return {{"model", {{"L", 12}, {"phi", 0.7}}},
          {"preparation", {{"inflation_time", 5}}},
          {"checkpoint", {{"every_seconds", 0.2}}},
          {"output", {{"snapshot_every", 1}}},
          {"forcing",
           {{"schedule", "ramp"}, {"start", 0.03}, {"stop", 0.01}, {"step", 0.01}, {"hold", 60}}}};
}

std::string write(const std::string& path, const json& j) {
  std::ofstream(path) << j.dump(2);
  return path;
}

void expect_same(const std::string& a, const std::string& b) {
  json ra = json::parse(std::ifstream(a + "/result.json"));
  json rb = json::parse(std::ifstream(b + "/result.json"));
  for (json* r : {&ra, &rb}) {
    r->erase("performance");
    r->erase("checksum");
  }
  EXPECT_EQ(ra, rb);
  const Outcome cmp =
      sh("/usr/bin/python3 " TEST_SOURCE_DIR "/h5_compare.py " + a + "/run.h5 " + b + "/run.h5");
  EXPECT_EQ(cmp.rc, 0) << cmp.output;
}

// `wetsim run SPEC --out DIR` stopped at a step as if signalled: its exit status (75).
int run_until(const std::string& spec, const std::string& dir, long step) {
  return sh(kSim + " run " + spec + " --out " + dir + " --interrupt-after-steps " +
            std::to_string(step) + " --quiet")
      .rc;
}

std::string checkpoint_step(const std::string& file) {
  const Outcome o = sh(kSim + " inspect " + file);
  const auto at = o.output.find(", step ");
  return o.rc == 0 && at != std::string::npos
             ? o.output.substr(at + 7, o.output.find(',', at + 7) - at - 7)
             : "invalid: " + o.output;
}

TEST(DiskFull, CheckpointAndRunFileWritesStopResumableThenFinishBitForBit) {
  const std::string dir = fresh("disk_run");
  const std::string spec = write(dir + "/spec.json", small_run());
  ASSERT_EQ(sh(kSim + " run " + spec + " --out " + dir + "/straight --quiet").rc, 0);

  SmallDisk disk(dir + "/small", "24m");
  ASSERT_TRUE(disk.mounted);
  const std::string run = disk.dir + "/run";
  ASSERT_EQ(run_until(spec, run, 30000), 75);
  const std::string before = checkpoint_step(run + "/checkpoint.bin");
  ASSERT_EQ(before, "30016") << "the interrupt lands on the next multiple of 64 steps";

  // 1. A checkpoint on a full disk: 64 more steps add two series rows, which fit in run.h5's
  // allocated chunks, so the checkpoint file is the write that fails.
  disk.fill();
  Outcome o = sh(kSim + " run --resume " + run + " --interrupt-after-steps 30050 --quiet");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("No space left on device"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(run + "/checkpoint"), std::string::npos) << o.output;
  EXPECT_EQ(checkpoint_step(run + "/checkpoint.bin"), before) << "the checkpoint survived intact";

  // 2. run.h5 on a full disk: the next snapshots need new chunks.
  disk.fill();
  o = sh(kSim + " run --resume " + run + " --quiet");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("No space left on device"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(run + "/run.h5"), std::string::npos) << o.output;
  EXPECT_EQ(checkpoint_step(run + "/checkpoint.bin"), before);
  EXPECT_FALSE(fs::exists(run + "/result.json"));

  // Space freed: the run resumes (cutting run.h5 back to the checkpoint) and ends as if never
  // stopped.
  disk.free_space();
  o = sh(kSim + " run --resume " + run + " --quiet");
  ASSERT_EQ(o.rc, 0) << o.output
                     << sh("df " + disk.dir + "; ls -la " + disk.dir + " " + run).output;
  expect_same(dir + "/straight", run);
}

// A tiny ramp study (4 runs at L = 12, each with an F_s), as the CLI tests use.
std::string tiny_study(const std::string& dir, const std::string& name) {
  const json j = {
      {"name", name},
      {"measurement", "F_s"},
      {"base",
       {{"model", {{"L", 12}}},
        {"preparation", {{"inflation_time", 5}}},
        {"forcing",
         {{"schedule", "ramp"},
          {"start", 0.03},
          {"stop", 0.002},
          {"step", 0.004},
          {"hold", 60},
          {"initial_hold", 60},
          {"stop_at_transition", true}}}}},
      {"axes", {{"model.phi", {0.68, 0.72}}, {"preparation.seed", {{"from", 1}, {"to", 2}}}}}};
  return write(dir + "/" + name + ".json", j);
}

std::string results_csv(const std::string& db, const std::string& study) {
  const Outcome o = sh(kSweep + " --db " + db + " results " + study + " --csv 2>/dev/null");
  EXPECT_EQ(o.rc, 0) << o.output;
  return o.output;
}

TEST(DiskFull, StoreTransactionOnAFullDiskStopsTheDriverAndLosesNothing) {
  const std::string dir = fresh("disk_store");
  const std::string ref = dir + "/ref/wetsweep.sqlite";
  ASSERT_EQ(sh(kSweep + " --db " + ref + " --jobs 2 launch " + tiny_study(dir, "one")).rc, 0);
  ASSERT_EQ(sh(kSweep + " --db " + ref + " --jobs 2 launch " + tiny_study(dir, "two")).rc, 0);

  // The store on a small disk, the run folders elsewhere (--runs).
  SmallDisk disk(dir + "/small", "4m");
  ASSERT_TRUE(disk.mounted);
  const std::string db = disk.dir + "/wetsweep.sqlite";
  const std::string runs = " --runs " + dir + "/runs";
  ASSERT_EQ(sh(kSweep + " --db " + db + runs + " --jobs 2 launch " + dir + "/one.json").rc, 0);
  const std::string one = results_csv(db, "one");
  disk.fill();
  Outcome o = sh(kSweep + " --db " + db + runs + " --jobs 2 launch " + dir + "/two.json");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("No space left on device"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(db), std::string::npos) << o.output;
  // The store is intact. (Reading it needs space too: its write-ahead log is created on
  // opening.)
  disk.free_space();
  EXPECT_EQ(sh("/usr/bin/python3 -c \"import sqlite3,sys; "
               "sys.exit(sqlite3.connect('" +
               db + "').execute('PRAGMA integrity_check').fetchone()[0] != 'ok')\"")
                .rc,
            0);
  EXPECT_EQ(results_csv(db, "one"), one);
  o = sh(kSweep + " --db " + db + runs + " --jobs 2 launch " + dir + "/two.json");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(results_csv(db, "two"), results_csv(ref, "two"));
  EXPECT_EQ(results_csv(db, "one"), results_csv(ref, "one"));
}

TEST(ReadOnly, FoldersAndStoreOnAReadOnlyFileSystemAreNamed) {
  const std::string dir = fresh("read_only");
  const std::string spec = write(dir + "/spec.json", small_run());
  SmallDisk disk(dir + "/ro", "64m");
  ASSERT_TRUE(disk.mounted);
  const std::string run = disk.dir + "/run";
  ASSERT_EQ(run_until(spec, run, 20000), 75);
  ASSERT_EQ(sh(kSweep + " --db " + disk.dir + "/store/wetsweep.sqlite --jobs 2 launch " +
               tiny_study(dir, "ro"))
                .rc,
            0);
  disk.read_only(true);
  Outcome o = sh(kSim + " run " + spec + " --out " + disk.dir + "/new --quiet");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find(disk.dir + "/new"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("Read-only file system"), std::string::npos) << o.output;
  o = sh(kSim + " run --resume " + run + " --quiet");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find(run), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("Read-only file system"), std::string::npos) << o.output;
  o = sh(kSweep + " --db " + disk.dir + "/store/wetsweep.sqlite --jobs 2 launch " + dir +
         "/ro.json");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find(disk.dir + "/store/wetsweep.sqlite"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("read"), std::string::npos) << o.output;
  // A new store in a read-only folder: the folder is named (not the lock file), and the dry
  // run, which would otherwise pass, says the same.
  for (const std::string where : {disk.dir, disk.dir + "/store/deeper"}) {
    for (const std::string dry : {"", " --dry-run"}) {
      o = sh(kSweep + " --db " + where + "/new.sqlite --jobs 2 launch" + dry + " " + dir + "/ro.json");
      EXPECT_EQ(o.rc, 4) << dry << " " << o.output;
      const std::string named = where == disk.dir ? disk.dir : disk.dir + "/store";
      EXPECT_NE(o.output.find("its folder " + named + " is not writable (Read-only file system)"),
                std::string::npos)
          << dry << " " << o.output;
    }
  }
  disk.read_only(false);
  o = sh(kSim + " run --resume " + run + " --quiet");
  EXPECT_EQ(o.rc, 0) << o.output;
}

TEST(MissingWetsim, LaunchNamesThePathAndRegistersNothing) {
  const std::string dir = fresh("no_wetsim");
  const std::string db = dir + "/store/wetsweep.sqlite";
  const Outcome o = sh(kSweep + " --db " + db + " --wetsim " + dir +
                       "/nowhere/wetsim --jobs 2 launch " + tiny_study(dir, "x"));
  EXPECT_NE(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find(dir + "/nowhere/wetsim"), std::string::npos) << o.output;
  // With the right engine the study then runs whole.
  EXPECT_EQ(sh(kSweep + " --db " + db + " --jobs 2 launch " + dir + "/x.json").rc, 0);
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Flips one byte of `file` at `offset` (from the end when negative).
void flip(const std::string& file, long offset) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(0, std::ios::end);
  const long size = f.tellg();
  const long at = offset < 0 ? size + offset : offset;
  f.seekg(at);
  char c = 0;
  f.get(c);
  f.seekp(at);
  f.put(static_cast<char>(c ^ 0x10));
}

TEST(Corruption, EachDamagedFileIsNamedAndItsRunWithheldFromResults) {
  const std::string dir = fresh("corrupt");
  const std::string db = dir + "/store/wetsweep.sqlite";
  ASSERT_EQ(sh(kSweep + " --db " + db + " --jobs 2 launch " + tiny_study(dir, "c")).rc, 0);
  const json clean = json::parse(sh(kSweep + " --db " + db + " results c --json").output);
  std::vector<std::string> ids;
  for (const auto& r : clean["runs"]) ids.push_back(r["run_id"]);
  ASSERT_EQ(ids.size(), 4u);
  for (const auto& p : clean["points"]) ASSERT_EQ(p["n_Fs"], 2) << p.dump();
  const fs::path store = fs::path(dir) / "store" / "wetsweep.sqlite.runs";
  // 0: one digit of result.json (it still parses): its checksum fails.
  {
    std::string text = slurp(store / ids[0] / "result.json");
    const auto at = text.find("\"phi_actual\": 0.") + 17;
    text[at] = text[at] == '1' ? '2' : '1';
    std::ofstream(store / ids[0] / "result.json") << text;
  }
  // 1: a byte in the middle of run.h5 (data or metadata: both are checksummed).
  flip((store / ids[1] / "run.h5").string(), long(fs::file_size(store / ids[1] / "run.h5") / 2));
  // 2: spec.json truncated.
  fs::resize_file(store / ids[2] / "spec.json", 40);
  // 3: result.json truncated.
  fs::resize_file(store / ids[3] / "result.json", 30);

  Outcome o = sh(kSweep + " --db " + db + " results c");
  EXPECT_EQ(o.rc, 1) << o.output;
  EXPECT_NE(o.output.find("4 run(s) withheld"), std::string::npos) << o.output;
  auto line_of = [&](const std::string& id) {
    const auto at = o.output.find("withheld " + id);
    return at == std::string::npos ? std::string()
                                   : o.output.substr(at, o.output.find('\n', at) - at);
  };
  EXPECT_NE(line_of(ids[0]).find("result.json: checksum mismatch"), std::string::npos) << o.output;
  EXPECT_NE(line_of(ids[1]).find("run.h5"), std::string::npos) << o.output;
  EXPECT_NE(line_of(ids[2]).find("spec.json"), std::string::npos) << o.output;
  EXPECT_NE(line_of(ids[3]).find("result.json"), std::string::npos) << o.output;
  // No point has a number left, and the JSON names the runs.
  const json after =
      json::parse(sh(kSweep + " --db " + db + " results c --json 2>/dev/null").output.substr(0));
  for (const auto& p : after["points"]) EXPECT_EQ(p["n_Fs"], 0) << p.dump();
  EXPECT_EQ(after["withheld"].size(), 4u);
  EXPECT_EQ(sh(kSweep + " --db " + db + " verify c").rc, 1);
}

TEST(Corruption, OneDamagedRunIsLeftOutOfItsPointOnly) {
  const std::string dir = fresh("corrupt_one");
  const std::string db = dir + "/store/wetsweep.sqlite";
  ASSERT_EQ(sh(kSweep + " --db " + db + " --jobs 2 launch " + tiny_study(dir, "c")).rc, 0);
  const json clean = json::parse(sh(kSweep + " --db " + db + " results c --json").output);
  const std::string victim = clean["runs"][0]["run_id"];
  const json point = clean["runs"][0]["point"];
  const fs::path h5 = fs::path(dir) / "store" / "wetsweep.sqlite.runs" / victim / "run.h5";
  flip(h5.string(), long(fs::file_size(h5) / 3));
  const Outcome o = sh(kSweep + " --db " + db + " results c --json 2>/dev/null");
  EXPECT_EQ(o.rc, 1);
  const json after = json::parse(o.output);
  ASSERT_EQ(after["points"].size(), clean["points"].size());
  for (std::size_t i = 0; i < after["points"].size(); ++i) {
    const json& a = after["points"][i];
    const json& c = clean["points"][i];
    const bool hit = a["phi"] == point["model.phi"];
    EXPECT_EQ(a["n_Fs"].get<int>(), c["n_Fs"].get<int>() - (hit ? 1 : 0)) << a.dump();
    if (!hit) EXPECT_EQ(a, c);
  }
  ASSERT_EQ(after["withheld"].size(), 1u);
  EXPECT_TRUE(after["withheld"].contains(victim));
}

TEST(Corruption, CheckpointsDamagedOneOrBothAreNamedAndTheIntactOneUsed) {
  const std::string dir = fresh("corrupt_ckpt");
  const std::string spec = write(dir + "/spec.json", small_run());
  ASSERT_EQ(sh(kSim + " run " + spec + " --out " + dir + "/straight --quiet").rc, 0);
  const std::string run = dir + "/run";
  ASSERT_EQ(run_until(spec, run, 20000), 75);
  ASSERT_EQ(sh(kSim + " run --resume " + run + " --interrupt-after-steps 40000 --quiet").rc, 75);
  ASSERT_TRUE(fs::exists(run + "/checkpoint.prev.bin"));
  // Both damaged: refused, naming both files.
  fs::copy(run, dir + "/both");
  flip(dir + "/both/checkpoint.bin", 5000);
  fs::resize_file(dir + "/both/checkpoint.prev.bin", 1000);
  Outcome o = sh(kSim + " run --resume " + dir + "/both --quiet");
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find(dir + "/both/checkpoint.bin"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(dir + "/both/checkpoint.prev.bin"), std::string::npos) << o.output;
  // The newest damaged: the previous one is used, and the run still ends bit for bit.
  flip(run + "/checkpoint.bin", -3);
  o = sh(kSim + " run --resume " + run + " --quiet");
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find(run + "/checkpoint.bin"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("from " + run + "/checkpoint.prev.bin"), std::string::npos) << o.output;
  expect_same(dir + "/straight", run);
}

TEST(Corruption, DamagedStoreIsNamedAndDetected) {
  const std::string dir = fresh("corrupt_db");
  const std::string db = dir + "/store/wetsweep.sqlite";
  ASSERT_EQ(sh(kSweep + " --db " + db + " --jobs 2 launch " + tiny_study(dir, "c")).rc, 0);
  fs::copy_file(db, dir + "/copy.sqlite");
  // A digit of an ingested result (the store's copy of a result.json): verify and results see
  // that the store no longer holds what the folder says.
  {
    const std::string bytes = slurp(db);
    const auto at = bytes.find("\"phi_actual\":0.") + 16;
    ASSERT_GT(at, 16u);
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(long(at));
    f.put(bytes[at] == '1' ? '2' : '1');
  }
  Outcome o = sh(kSweep + " --db " + db + " verify c");
  EXPECT_EQ(o.rc, 1) << o.output;
  EXPECT_NE(o.output.find("not the result the store ingested"), std::string::npos) << o.output;
  EXPECT_EQ(sh(kSweep + " --db " + db + " results c").rc, 1);
  // The store's copy made unparsable (its first brace flipped): still a mismatch. (nlohmann's
  // != is false when one side failed to parse, and verify once took that for equal.)
  fs::copy_file(dir + "/copy.sqlite", db, fs::copy_options::overwrite_existing);
  {
    const std::string bytes = slurp(db);
    // The document's first member, sorted by name as the store keeps it: "build" since
    // results record their build, "checksum" before.
    auto at = bytes.find("{\"build\":{");
    if (at == std::string::npos) at = bytes.find("{\"checksum\":");
    ASSERT_NE(at, std::string::npos);
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(long(at));
    f.put('z');
  }
  o = sh(kSweep + " --db " + db + " verify c");
  EXPECT_EQ(o.rc, 1) << o.output;
  EXPECT_NE(o.output.find("not the result the store ingested"), std::string::npos) << o.output;
  // Its first page (the schema) overwritten after the header: named and said to be damaged.
  fs::copy_file(dir + "/copy.sqlite", db, fs::copy_options::overwrite_existing);
  {
    std::fstream f(db, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    for (int i = 0; i < 200; ++i) f.put('\x5a');
  }
  o = sh(kSweep + " --db " + db + " verify c");
  EXPECT_NE(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find(db), std::string::npos) << o.output;
  EXPECT_TRUE(o.output.find("malformed") != std::string::npos ||
              o.output.find("integrity_check") != std::string::npos)
      << o.output;
}

}  // namespace
