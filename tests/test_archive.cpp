// wetsweep archive and restore: a study moved mid-run (its driver stopped by SIGTERM, killed
// with -9, or still running) and resumed under another path ends with the results and run.h5
// datasets of a straight run; kill -9 during archive leaves no file under the final name; a
// full disk during restore leaves the target store as it was; conflicts are refused by name and
// identical runs skipped; an archive of an older store schema restores by the migrations; and
// 1,000 fuzzed archives (flipped bits, truncation, lying manifests, paths with .. or absolute,
// links) never crash restore, never write outside the target folders and never put a wrong
// byte in a store; a run that ended between the snapshot and the copy of its folder is booked.
#include <archive.h>
#include <archive_entry.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>

#include "archive/archive_format.h"
#include "archive/sha256.h"
#include "archive/tar_stream.h"
#include "run_store.h"
#include "shell.h"
#include "temp_dir.h"
#include "tiny_study.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetsim::testing::Outcome;
using wetsim::testing::read_file;
using wetsim::testing::sh;

const std::string kSweep = WETSWEEP_EXE;
const std::string kWetsim = WETSIM_EXE;

std::string fresh(const std::string& name) {
  return wetsim::testing::fresh_test_dir("archive_test", name);
}

// Four ramp runs of 124-132 disks, checkpointing every 0.1 s: long enough (about a second
// each) that a signal lands mid-run, as in test_wetsweep_cli.
std::string write_study(const std::string& dir, double hold = 150) {
  json j = wetsim::testing::transition_ramp_study("moving", hold, 2);
  j["base"]["checkpoint"] = {{"every_seconds", 0.1}};
  j["base"]["forcing"]["stop"] = 0.02;
  j["base"]["forcing"]["stop_at_transition"] = false;
  const std::string path = dir + "/moving.json";
  std::ofstream(path) << j.dump(2);
  return path;
}

std::string sweep(const std::string& db, const std::string& args) {
  return kSweep + " --db " + db + " " + args;
}

pid_t spawn(const std::vector<std::string>& argv, bool quiet = false) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (quiet) {  // the fuzzed restores' thousand refusals are not the log's to keep
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Waits (on the files, not on a clock) until a run folder under `root` holds a checkpoint
// but no result, and, if `done_too`, another run has ended.
bool wait_mid_study(const fs::path& root, bool done_too) {
  for (int i = 0; i < 24000; ++i) {  // a generous bound, reached only if nothing ever happens
    bool mid = false, done = false;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(root, ec)) {
      const bool ended = fs::exists(e.path() / "result.json");
      done = done || ended;
      mid = mid || (!ended && fs::exists(e.path() / "checkpoint.bin"));
    }
    if (mid && (done || !done_too)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Per run: state, the engine's per-step numbers and critical forces (bit-exact across moves).
std::map<std::string, json> run_table(const std::string& db, const fs::path& runs) {
  const Outcome o = sh(sweep(db, "results moving --json"));
  EXPECT_EQ(o.rc, 0) << o.output;
  std::map<std::string, json> out;
  const json all = json::parse(o.output.substr(o.output.find('{')));
  for (const auto& r : all["runs"]) {
    const std::string id = r["run_id"];
    const json res = json::parse(read_file(runs / id / "result.json"));
    out[id] = {{"state", r["state"]}, {"steps", res["steps"]}, {"critical", res["critical"]}};
  }
  return out;
}

// Every run's run.h5 holds the same datasets with the same bytes as the reference's.
void expect_same_run_files(const fs::path& ref_runs, const fs::path& runs,
                           const std::map<std::string, json>& table) {
  for (const auto& [id, row] : table) {
    const Outcome o = sh("/usr/bin/python3 " TEST_SOURCE_DIR "/h5_compare.py " +
                         (ref_runs / id / "run.h5").string() + " " + (runs / id / "run.h5").string());
    EXPECT_EQ(o.rc, 0) << id << ": " << o.output;
  }
}

struct Reference {
  std::string db;
  fs::path runs;
  std::map<std::string, json> table;
};

Reference straight_run(const std::string& dir) {
  Reference r{dir + "/ref/s.sqlite", dir + "/ref/s.sqlite.runs", {}};
  const Outcome o = sh(sweep(r.db, "--jobs 2 launch " + write_study(dir)));
  EXPECT_EQ(o.rc, 0) << o.output;
  r.table = run_table(r.db, r.runs);
  EXPECT_EQ(r.table.size(), 4u);
  return r;
}

// Archive the study of `db`, restore it into a fresh store with its run folders elsewhere,
// go on there (resume, or `launch` of the same study file) and compare with the straight run.
void move_resume_and_compare(const std::string& dir, const std::string& db, const Reference& ref,
                             bool by_launch = false) {
  const std::string archive = dir + "/moving.wsa";
  Outcome o = sh(sweep(db, "archive moving --out " + archive));
  ASSERT_EQ(o.rc, 0) << o.output;
  const std::string there = dir + "/elsewhere/store/s.sqlite";
  const fs::path runs = dir + "/elsewhere/scratch/runs";
  o = sh(sweep(there, "--runs " + runs.string() + " restore " + archive));
  ASSERT_EQ(o.rc, 0) << o.output;
  o = sh(sweep(there, by_launch ? "--jobs 2 launch " + dir + "/moving.json" : "--jobs 2 resume"));
  ASSERT_EQ(o.rc, 0) << o.output;
  if (by_launch) EXPECT_NE(o.output.find("4 runs, 0 new"), std::string::npos) << o.output;
  const auto table = run_table(there, runs);
  EXPECT_EQ(table, ref.table);
  expect_same_run_files(ref.runs, runs, table);
  o = sh(sweep(there, "verify"));
  EXPECT_EQ(o.rc, 0) << o.output;
}

TEST(ArchiveRestore, StudyStoppedBySigtermMovesAndGoesOnByLaunchBitForBit) {
  const std::string dir = fresh("sigterm");
  const Reference ref = straight_run(dir);
  const std::string db = dir + "/here/s.sqlite";
  const pid_t driver = spawn({kSweep, "--db", db, "--jobs", "2", "launch", write_study(dir)});
  ASSERT_TRUE(wait_mid_study(dir + "/here/s.sqlite.runs", false));
  ::kill(driver, SIGTERM);
  ASSERT_EQ(wait_exit(driver), 75);  // every worker checkpointed
  const Outcome st = sh(sweep(db, "status moving"));
  EXPECT_NE(st.output.find("interrupted"), std::string::npos) << st.output;
  move_resume_and_compare(dir, db, ref, /*by_launch=*/true);
}

TEST(ArchiveRestore, StudyWhoseDriverWasKilledMovesAndResumesBitForBit) {
  const std::string dir = fresh("kill9");
  const Reference ref = straight_run(dir);
  const std::string db = dir + "/here/s.sqlite";
  const pid_t driver = spawn({kSweep, "--db", db, "--jobs", "2", "launch", write_study(dir)});
  ASSERT_TRUE(wait_mid_study(dir + "/here/s.sqlite.runs", false));
  ::kill(driver, SIGKILL);
  EXPECT_EQ(wait_exit(driver), 128 + SIGKILL);
  // The store still says running; its orphaned workers may still be writing their folders
  // while the archive copies them.
  const Outcome st = sh(sweep(db, "status moving"));
  EXPECT_NE(st.output.find("running"), std::string::npos) << st.output;
  move_resume_and_compare(dir, db, ref);
}

TEST(ArchiveRestore, ArchiveTakenWhileTheDriverRunsIsTheStateAtOneInstant) {
  const std::string dir = fresh("live");
  const Reference ref = straight_run(dir);
  const std::string db = dir + "/here/s.sqlite";
  const pid_t driver = spawn({kSweep, "--db", db, "--jobs", "1", "launch", write_study(dir)});
  ASSERT_TRUE(wait_mid_study(dir + "/here/s.sqlite.runs", true));
  const std::string archive = dir + "/live.wsa";
  Outcome o = sh(sweep(db, "archive moving --out " + archive));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(wait_exit(driver), 0);  // the driver went on and finished beside the archive
  const std::string there = dir + "/elsewhere/s.sqlite";
  o = sh(sweep(there, "restore " + archive));
  ASSERT_EQ(o.rc, 0) << o.output;
  o = sh(sweep(there, "status moving"));
  EXPECT_EQ(o.output.find("done 4"), std::string::npos) << "archived after the end: " << o.output;
  o = sh(sweep(there, "--jobs 2 resume"));
  ASSERT_EQ(o.rc, 0) << o.output;
  const auto table = run_table(there, dir + "/elsewhere/s.sqlite.runs");
  EXPECT_EQ(table, ref.table);
  expect_same_run_files(ref.runs, dir + "/elsewhere/s.sqlite.runs", table);
}

TEST(ArchiveRestore, KillMinusNineDuringArchiveLeavesNoFileUnderTheFinalName) {
  const std::string dir = fresh("killarchive");
  const std::string db = dir + "/here/s.sqlite";
  ASSERT_EQ(sh(sweep(db, "--jobs 2 launch " + write_study(dir, 10))).rc, 0);
  // A wetsim that stops in the middle of the archive (when the archive verifies the first run
  // folder) until the test has killed the archive: the kill lands mid-write, whatever the load.
  const std::string fifo = dir + "/hold", mark = dir + "/reached", wrapper = dir + "/wetsim";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::ofstream(wrapper) << "#!/bin/sh\ntouch " << mark << "\ncat " << fifo << " > /dev/null\nexec "
                         << kWetsim << " \"$@\"\n";
  fs::permissions(wrapper, fs::perms::owner_all);
  const std::string archive = dir + "/out/moving.wsa";
  fs::create_directories(dir + "/out");
  const pid_t a = spawn({kSweep, "--db", db, "--wetsim", wrapper, "archive", "moving", "--out", archive});
  while (!fs::exists(mark)) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(a, SIGKILL);
  EXPECT_EQ(wait_exit(a), 128 + SIGKILL);
  { std::ofstream release(fifo); }  // let the wrapper go
  EXPECT_FALSE(fs::exists(archive));
  bool partial = false;  // the half-written file is there, under its temporary name
  for (const auto& e : fs::directory_iterator(dir + "/out"))
    partial = partial || e.path().filename().string().rfind("moving.wsa.tmp.", 0) == 0;
  EXPECT_TRUE(partial);
  // And a restore of the final name finds nothing to restore.
  Outcome o = sh(sweep(dir + "/t/s.sqlite", "restore " + archive));
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("no such archive file"), std::string::npos) << o.output;
  // The next archive to that name takes the dead one's leftovers away and writes the file.
  o = sh(sweep(db, "archive moving --out " + archive));
  ASSERT_EQ(o.rc, 0) << o.output;
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir + "/out")) left.push_back(e.path().filename());
  EXPECT_EQ(left, std::vector<std::string>{"moving.wsa"});
}

// Every run folder is verified against the store before it goes in: a done run whose
// result.json is no longer the one the store ingested stops the archive, named, and no file
// appears under the final name.
TEST(ArchiveRestore, ARunFolderThatDoesNotVerifyIsNamedAndNothingIsArchived) {
  const std::string dir = fresh("damaged");
  const std::string db = dir + "/here/s.sqlite";
  ASSERT_EQ(sh(sweep(db, "--jobs 2 launch " + write_study(dir, 10))).rc, 0);
  const json runs = json::parse(sh(sweep(db, "results moving --json")).output)["runs"];
  const std::string id = runs[1]["run_id"];
  const fs::path result = fs::path(dir) / "here" / "s.sqlite.runs" / id / "result.json";
  std::string text = read_file(result);
  const auto at = text.find("\"n_disks\": ");
  ASSERT_NE(at, std::string::npos) << text;
  text[at + 12] = text[at + 12] == '9' ? '8' : '9';  // still JSON, another number
  std::ofstream(result, std::ios::binary) << text;
  const Outcome o = sh(sweep(db, "archive moving --out " + dir + "/moving.wsa"));
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("run " + id + ": its folder does not verify"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("result.json"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(dir + "/moving.wsa"));
}

// What a store holds, as the commands show it: its studies and each study's runs and results.
std::string store_content(const std::string& db) {
  std::string all = sh(sweep(db, "studies --json")).output;
  for (const char* study : {"small", "moving"}) all += sh(sweep(db, std::string("results ") + study + " --json")).output;
  return all;
}

std::set<std::string> files_under(const fs::path& root) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(root, ec))
    if (!e.is_directory()) out.insert(fs::relative(e.path(), root).string());
  return out;
}

TEST(ArchiveRestore, FullDiskDuringRestoreLeavesTheTargetStoreUnchanged) {
  const std::string dir = fresh("fulldisk");
  // Two studies: a small one restored first onto the small disk, then a larger one that does
  // not fit.
  json small = wetsim::testing::tiny_ramp_study("small", 2);
  std::ofstream(dir + "/small.json") << small.dump();
  ASSERT_EQ(sh(sweep(dir + "/a/s.sqlite", "--jobs 2 launch " + dir + "/small.json")).rc, 0);
  ASSERT_EQ(sh(sweep(dir + "/a/s.sqlite", "archive small --out " + dir + "/small.wsa")).rc, 0);
  ASSERT_EQ(sh(sweep(dir + "/b/s.sqlite", "--jobs 2 launch " + write_study(dir))).rc, 0);
  ASSERT_EQ(sh(sweep(dir + "/b/s.sqlite", "archive moving --out " + dir + "/moving.wsa")).rc, 0);
  const std::string disk = dir + "/disk";
  fs::create_directories(disk);
  ASSERT_EQ(sh("mount -t tmpfs -o size=3m tmpfs " + disk).rc, 0) << "these tests need root";
  struct Unmount {
    std::string d;
    ~Unmount() { sh("umount -l " + d); }
  } unmount{disk};
  const std::string db = disk + "/s.sqlite";
  ASSERT_EQ(sh(sweep(db, "restore " + dir + "/small.wsa")).rc, 0);
  const std::string before = store_content(db);
  const std::set<std::string> files_before = files_under(disk);
  std::uint64_t payload = 0;  // what the larger archive unpacks to
  {
    wetsweep::TarReader tar(dir + "/moving.wsa");
    wetsweep::TarEntry e;
    while (tar.next(e)) payload += tar.read([](const char*, std::size_t) {}).size;
  }
  // Free space from none to just short of the payload and its store rows: each restore fails
  // somewhere else (a staged file, a run folder, the store's commit), and each leaves the
  // store and the disk as they were.
  int failures = 0;
  for (const double share : {0.0, 0.05, 0.3, 0.6, 0.9, 1.0}) {
    const auto avail = fs::space(disk).available;
    const std::uint64_t leave = static_cast<std::uint64_t>(share * double(payload));
    if (avail > leave) {
      ASSERT_EQ(sh("fallocate -l " + std::to_string(avail - leave) + " " + disk + "/filler").rc, 0);
    }
    const Outcome o = sh(sweep(db, "restore " + dir + "/moving.wsa"));
    fs::remove(disk + "/filler");
    if (o.rc == 0) break;  // it fitted: the levels have passed the point of failing
    ++failures;
    EXPECT_EQ(o.rc, 4) << share << ": " << o.output;
    EXPECT_TRUE(o.output.find("No space left on device") != std::string::npos ||
                o.output.find("disk is full") != std::string::npos)
        << share << ": " << o.output;
    EXPECT_EQ(store_content(db), before) << share;
    EXPECT_EQ(files_under(disk), files_before) << share;
  }
  EXPECT_GE(failures, 4);
  std::cout << "restores that failed for want of space: " << failures << "\n";
  // With room, the same archive restores into the same store.
  ASSERT_EQ(sh(sweep(db, "restore " + dir + "/moving.wsa")).rc, 0);
  EXPECT_EQ(sh(sweep(db, "verify")).rc, 0);
}

TEST(ArchiveRestore, ConflictsAreRefusedByNameAndIdenticalRunsSkipped) {
  const std::string dir = fresh("conflicts");
  const std::string db = dir + "/a/s.sqlite";
  ASSERT_EQ(sh(sweep(db, "--jobs 2 launch " + write_study(dir, 10))).rc, 0);
  const std::string archive = dir + "/moving.wsa";
  ASSERT_EQ(sh(sweep(db, "archive moving --out " + archive)).rc, 0);
  // The same archive twice into one store: the second time every run is there already.
  const std::string there = dir + "/b/s.sqlite";
  ASSERT_EQ(sh(sweep(there, "restore " + archive)).rc, 0);
  const std::string before = store_content(there);
  Outcome o = sh(sweep(there, "restore " + archive));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("0 runs added"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("4 already there"), std::string::npos) << o.output;
  EXPECT_EQ(store_content(there), before);
  // A run folder the target lost (a scratch purge): the archive puts it back, the rows as
  // they were, and the store verifies again.
  const json runs = json::parse(sh(sweep(there, "results moving --json")).output)["runs"];
  const std::string id = runs[0]["run_id"];
  const std::string kept = read_file(dir + "/b/s.sqlite.runs/" + id + "/result.json");
  fs::remove_all(dir + "/b/s.sqlite.runs/" + id);
  EXPECT_NE(sh(sweep(there, "verify")).rc, 0);
  o = sh(sweep(there, "restore " + archive));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("1 of them had lost their folder: put back"), std::string::npos) << o.output;
  EXPECT_EQ(read_file(dir + "/b/s.sqlite.runs/" + id + "/result.json"), kept);
  EXPECT_EQ(store_content(there), before);
  EXPECT_EQ(sh(sweep(there, "verify")).rc, 0);
  // A run folder of the target with other bytes: refused, naming the run and the file.
  { std::ofstream(dir + "/b/s.sqlite.runs/" + id + "/worker.log", std::ios::app) << "edited\n"; }
  o = sh(sweep(there, "restore " + archive));
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("run " + id), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("worker.log"), std::string::npos) << o.output;
  EXPECT_EQ(store_content(there), before);
  // A study of the same name with another definition: refused by name.
  const std::string other = dir + "/c/s.sqlite";
  std::ofstream(dir + "/other.json") << wetsim::testing::tiny_ramp_study("moving", 3).dump();
  ASSERT_EQ(sh(sweep(other, "--jobs 2 launch " + dir + "/other.json")).rc, 0);
  const std::string other_before = store_content(other);
  o = sh(sweep(other, "restore " + archive));
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("study 'moving' is in the target store with another definition"),
            std::string::npos)
      << o.output;
  EXPECT_EQ(store_content(other), other_before);
  // A store another process holds the driver lock of: refused, the store untouched.
  o = sh("flock " + there + ".lock " + sweep(there, "restore " + archive));
  EXPECT_EQ(o.rc, 4) << o.output;
  EXPECT_NE(o.output.find("in use by another driver"), std::string::npos) << o.output;
  EXPECT_EQ(store_content(there), before);
  // --runs elsewhere than where the target store keeps its folders: refused.
  o = sh(sweep(there, "--runs " + dir + "/elsewhere restore " + archive));
  EXPECT_EQ(o.rc, 2) << o.output;
  EXPECT_NE(o.output.find("keeps its run folders in"), std::string::npos) << o.output;
}

TEST(ArchiveRestore, WithoutSnapshotsKeepsResultsAndSeriesAndDropsTheFrames) {
  const std::string dir = fresh("thin");
  const std::string db = dir + "/a/s.sqlite";
  json j = wetsim::testing::tiny_ramp_study("moving", 20);
  j["base"]["output"] = {{"snapshot_every", 5}};
  std::ofstream(dir + "/moving.json") << j.dump();
  ASSERT_EQ(sh(sweep(db, "--jobs 2 launch " + dir + "/moving.json")).rc, 0);
  ASSERT_EQ(sh(sweep(db, "archive moving --out " + dir + "/full.wsa")).rc, 0);
  const Outcome o = sh(sweep(db, "archive moving --without-snapshots --out " + dir + "/thin.wsa"));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("run.h5 without snapshots"), std::string::npos) << o.output;
  EXPECT_LT(fs::file_size(dir + "/thin.wsa"), fs::file_size(dir + "/full.wsa") / 2);
  const std::string there = dir + "/b/s.sqlite";
  ASSERT_EQ(sh(sweep(there, "restore " + dir + "/thin.wsa")).rc, 0);
  EXPECT_EQ(sh(sweep(there, "verify")).rc, 0);
  const json a = json::parse(sh(sweep(db, "results moving --json")).output);
  const json b = json::parse(sh(sweep(there, "results moving --json")).output);
  EXPECT_EQ(a["points"], b["points"]);
  for (const auto& r : a["runs"]) {
    const std::string id = r["run_id"];
    EXPECT_EQ(read_file(dir + "/a/s.sqlite.runs/" + id + "/result.json"), read_file(dir + "/b/s.sqlite.runs/" + id + "/result.json"));
    // The series, value for value; no frame left.
    const auto rows = [&](const std::string& side) {  // the CSV below its comment line
      const std::string csv = sh(kWetsim + " series " + dir + "/" + side + "/s.sqlite.runs/" + id).output;
      return csv.substr(csv.find('\n') + 1);
    };
    EXPECT_EQ(rows("a"), rows("b"));
    const Outcome frames = sh("/usr/bin/python3 -c \"import h5py; f = h5py.File('" + dir + "/b/s.sqlite.runs/" + id +
                              "/run.h5'); print(f['particles/all/position/value'].shape[0], "
                              "f['observables/series/t'].shape[0])\"");
    EXPECT_EQ(frames.output.substr(0, 2), "0 ") << frames.output;
  }
}

// A bisection archived without snapshots between its rounds: the chains' fluid ends, finished
// before the move, arrive without their continuation states, so their confirming extensions
// run from the beginning on the other side, and end in the bits of a straight run.
TEST(ArchiveRestore, BisectionMovedWithoutSnapshotsExtendsItsTrialsToTheSameBits) {
  const std::string dir = fresh("thinbisection");
  json j = wetsim::testing::tiny_bisection_study("moving");
  j["bisection"]["confirm_extensions"] = 1;
  std::ofstream(dir + "/bis.json") << j.dump();
  const std::string ref = dir + "/ref/s.sqlite";
  ASSERT_EQ(sh(sweep(ref, "--jobs 2 launch " + dir + "/bis.json")).rc, 0);
  const auto table = [&](const std::string& db, const fs::path& runs) {
    std::map<std::string, json> out;
    const json all = json::parse(sh(sweep(db, "results moving --json")).output);
    for (const auto& r : all["runs"]) {
      const std::string id = r["run_id"];
      const json res = json::parse(read_file(runs / id / "result.json"));
      out[id] = {{"state", r["state"]}, {"steps", res["steps"]}, {"critical", res["critical"]}};
    }
    return out;
  };
  const auto ref_table = table(ref, dir + "/ref/s.sqlite.runs");
  const std::string db = dir + "/here/s.sqlite";
  const pid_t driver = spawn({kSweep, "--db", db, "--jobs", "2", "launch", dir + "/bis.json"}, true);
  // Until round 0's four trials have ended (two chains, two trials a round).
  for (int ended = 0; ended < 4;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ended = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir + "/here/s.sqlite.runs", ec))
      ended += fs::exists(e.path() / "result.json");
  }
  ::kill(driver, SIGTERM);
  wait_exit(driver);
  ASSERT_EQ(sh(sweep(db, "archive moving --without-snapshots --out " + dir + "/thin.wsa")).rc, 0);
  const std::string there = dir + "/there/s.sqlite";
  ASSERT_EQ(sh(sweep(there, "restore " + dir + "/thin.wsa")).rc, 0);
  const Outcome o = sh(sweep(there, "--jobs 2 resume"));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(table(there, dir + "/there/s.sqlite.runs"), ref_table);
  int from_start = 0;
  for (const auto& [id, row] : ref_table)
    from_start += read_file(dir + "/there/s.sqlite.runs/" + id + "/worker.log").find("running from the start") !=
                  std::string::npos;
  EXPECT_GE(from_start, 1) << "no extension had to start again";
}

// Copies the rows of every table of `from` into the same tables of `to` (an older schema):
// the columns both have.
void copy_rows(const std::string& from, const std::string& to) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(to.c_str(), &db), SQLITE_OK);
  const auto exec = [&](const std::string& sql) {
    char* err = nullptr;
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err), SQLITE_OK) << sql << ": " << (err ? err : "");
    sqlite3_free(err);
  };
  exec("ATTACH DATABASE '" + from + "' AS src");
  std::vector<std::string> tables;
  sqlite3_exec(
      db, "SELECT name FROM main.sqlite_master WHERE type = 'table'",
      [](void* out, int, char** v, char**) {
        static_cast<std::vector<std::string>*>(out)->push_back(v[0]);
        return 0;
      },
      &tables, nullptr);
  exec("PRAGMA foreign_keys = OFF");
  for (const std::string& t : tables) {
    std::vector<std::string> cols;
    sqlite3_exec(
        db, ("SELECT name FROM pragma_table_info('" + t + "', 'main')").c_str(),
        [](void* out, int, char** v, char**) {
          static_cast<std::vector<std::string>*>(out)->push_back(v[0]);
          return 0;
        },
        &cols, nullptr);
    std::string list;
    for (const auto& c : cols) list += (list.empty() ? "" : ", ") + c;
    exec("INSERT INTO main." + t + " (" + list + ") SELECT " + list + " FROM src." + t);
  }
  exec("DETACH DATABASE src");
  sqlite3_close(db);
}

// The entries of an archive, read back whole (the test archives are small).
struct Entries {
  std::vector<std::pair<std::string, std::string>> files;  // name, bytes (manifest excluded)
  json manifest;
};

Entries read_entries(const std::string& path) {
  Entries out;
  wetsweep::TarReader tar(path);
  wetsweep::TarEntry e;
  while (tar.next(e)) {
    std::string bytes;
    tar.read([&](const char* p, std::size_t n) { bytes.append(p, n); });
    if (e.name == wetsweep::kArchiveManifestEntry)
      out.manifest = json::parse(bytes);
    else
      out.files.emplace_back(e.name, bytes);
  }
  return out;
}

std::string sha(const std::string& bytes) {
  wetsweep::Sha256 h;
  h.add(bytes.data(), bytes.size());
  return h.hex();
}

// Writes entries and a manifest as libarchive does for wetsweep, with the chance to write a
// link or a folder in the place of entry `odd` (type AE_IFLNK or AE_IFDIR).
void write_entries(const std::string& path, const Entries& in, int odd = -1, int odd_type = 0) {
  ::archive* a = archive_write_new();
  archive_write_set_format_pax_restricted(a);
  archive_write_add_filter_zstd(a);
  ASSERT_EQ(archive_write_open_filename(a, path.c_str()), ARCHIVE_OK);
  const auto put = [&](const std::string& name, const std::string& bytes, int type) {
    archive_entry* e = archive_entry_new();
    archive_entry_set_pathname(e, name.c_str());
    archive_entry_set_filetype(e, type);
    archive_entry_set_perm(e, 0644);
    if (type == AE_IFLNK) archive_entry_set_symlink(e, "/etc/passwd");
    archive_entry_set_size(e, type == AE_IFREG ? static_cast<la_int64_t>(bytes.size()) : 0);
    archive_write_header(a, e);
    if (type == AE_IFREG) archive_write_data(a, bytes.data(), bytes.size());
    archive_entry_free(e);
  };
  for (std::size_t i = 0; i < in.files.size(); ++i)
    put(in.files[i].first, in.files[i].second, int(i) == odd ? odd_type : AE_IFREG);
  put(wetsweep::kArchiveManifestEntry, in.manifest.dump(1), AE_IFREG);
  archive_write_close(a);
  archive_write_free(a);
}

Entries relisted(Entries e) {  // the manifest made true to the entries again
  e.manifest["entries"] = json::array();
  for (const auto& [name, bytes] : e.files)
    e.manifest["entries"].push_back({{"name", name}, {"size", bytes.size()}, {"sha256", sha(bytes)}});
  return e;
}

TEST(ArchiveRestore, ArchiveOfAnOlderStoreSchemaRestoresByTheMigrations) {
  const std::string dir = fresh("older");
  const std::string db = dir + "/a/s.sqlite";
  ASSERT_EQ(sh(sweep(db, "--jobs 2 launch " + write_study(dir, 10))).rc, 0);
  ASSERT_EQ(sh(sweep(db, "archive moving --out " + dir + "/new.wsa")).rc, 0);
  Entries e = read_entries(dir + "/new.wsa");
  // The snapshot again, at schema 9 (before the result stamps and the covering indexes).
  std::ofstream(dir + "/snap11.sqlite", std::ios::binary) << e.files.front().second;
  wetstore::Store::create_at_version(dir + "/snap9.sqlite", 9);
  copy_rows(dir + "/snap11.sqlite", dir + "/snap9.sqlite");
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open((dir + "/snap9.sqlite").c_str(), &raw), SQLITE_OK);
  sqlite3_exec(raw, "PRAGMA journal_mode = DELETE", nullptr, nullptr, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, "PRAGMA user_version", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), 9);
  sqlite3_finalize(st);
  sqlite3_close(raw);
  e.files.front().second = read_file(dir + "/snap9.sqlite");
  e = relisted(e);
  e.manifest["versions"]["store_schema"] = 9;
  write_entries(dir + "/old.wsa", e);
  const std::string there = dir + "/b/s.sqlite";
  const Outcome o = sh(sweep(there, "restore " + dir + "/old.wsa"));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(run_table(there, dir + "/b/s.sqlite.runs"), run_table(db, dir + "/a/s.sqlite.runs"));
  EXPECT_EQ(sh(sweep(there, "verify")).rc, 0);
}

// A run the snapshot saw running whose folder, read a moment later, held its result (it ended
// between the two): it arrives booked as done with that result, not to be run again; one the
// snapshot saw running without a result arrives interrupted, its attempt closed.
TEST(ArchiveRestore, ARunThatEndedAfterTheSnapshotIsBookedAndOneStillRunningIsInterrupted) {
  const std::string dir = fresh("endedmeanwhile");
  const std::string db = dir + "/a/s.sqlite";
  ASSERT_EQ(sh(sweep(db, "--jobs 2 launch " + write_study(dir, 10))).rc, 0);
  ASSERT_EQ(sh(sweep(db, "archive moving --out " + dir + "/done.wsa")).rc, 0);
  Entries e = read_entries(dir + "/done.wsa");
  const std::string snap = dir + "/snap.sqlite";
  std::ofstream(snap, std::ios::binary) << e.files.front().second;
  // The snapshot as it would have been a moment before two of the runs were booked: one with
  // its result in its folder, one (its files the same) whose result.json we leave out.
  std::vector<std::string> ids;
  for (const auto& [name, bytes] : e.files)
    if (name.size() > 21 && name.compare(21, std::string::npos, "/result.json") == 0)
      ids.push_back(name.substr(5, 16));
  ASSERT_GE(ids.size(), 2u);
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(snap.c_str(), &raw), SQLITE_OK);
  for (const std::string& id : {ids[0], ids[1]}) {
    const std::string sql =
        "DELETE FROM results WHERE run_id = '" + id + "'; UPDATE runs SET state = 'running', pid = 4242 "
        "WHERE run_id = '" + id + "'; UPDATE attempts SET ended_at = NULL, end_state = NULL "
        "WHERE run_id = '" + id + "';";
    ASSERT_EQ(sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  }
  sqlite3_close(raw);
  e.files.front().second = read_file(snap);
  std::erase_if(e.files, [&](const auto& f) { return f.first == "runs/" + ids[1] + "/result.json"; });
  write_entries(dir + "/meanwhile.wsa", relisted(e));
  const std::string there = dir + "/b/s.sqlite";
  Outcome o = sh(sweep(there, "restore " + dir + "/meanwhile.wsa"));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_NE(o.output.find("1 ended meanwhile and booked"), std::string::npos) << o.output;
  const json before = json::parse(sh(sweep(there, "results moving --json")).output);
  std::map<std::string, std::string> state;
  for (const auto& r : before["runs"]) state[r["run_id"]] = r["state"];
  EXPECT_EQ(state[ids[0]], "done");
  EXPECT_EQ(state[ids[1]], "interrupted");
  o = sh(sweep(there, "history " + ids[1].substr(0, 8) + " --json"));
  ASSERT_EQ(o.rc, 0) << o.output;
  const json hist = json::parse(o.output)["history"];
  EXPECT_EQ(hist.back()["end_state"], "interrupted") << hist.dump();
  EXPECT_NE(hist.back()["reason"].get<std::string>().find("archived while running"), std::string::npos);
  // resume runs the interrupted one again (afresh, as its folder has no checkpoint to go on
  // from), and every result equals the original store's.
  o = sh(sweep(there, "--jobs 2 resume"));
  ASSERT_EQ(o.rc, 0) << o.output;
  EXPECT_EQ(run_table(there, dir + "/b/s.sqlite.runs"), run_table(db, dir + "/a/s.sqlite.runs"));
  EXPECT_EQ(sh(sweep(there, "verify")).rc, 0);
}

TEST(ArchiveRestore, FuzzedArchivesNeverCrashWriteOutsideOrPutAWrongByteInAStore) {
  const std::string dir = fresh("fuzz");
  const std::string db = dir + "/a/s.sqlite";
  ASSERT_EQ(sh(sweep(db, "--jobs 2 launch " + write_study(dir, 5))).rc, 0);
  const std::string good = dir + "/good.wsa";
  ASSERT_EQ(sh(sweep(db, "archive moving --out " + good)).rc, 0);
  const std::string good_bytes = read_file(good);
  const Entries entries = read_entries(good);
  ASSERT_GE(entries.files.size(), 10u);

  // What a restore of the good archive gives: every file's checksum and the store's results.
  const fs::path sandbox = dir + "/sandbox";
  const std::string target_db = (sandbox / "target/s.sqlite").string();
  const auto restored = [&] {
    std::map<std::string, std::string> out;
    for (const std::string& f : files_under(sandbox / "target"))
      if (f.find('/') != std::string::npos) out[f] = wetsweep::sha256_of_file((sandbox / "target" / f).string());
    return out;
  };
  fs::create_directories(sandbox);
  ASSERT_EQ(sh(sweep(target_db, "restore " + good)).rc, 0);
  const auto good_files = restored();
  const std::string good_results = sh(sweep(target_db, "results moving --json")).output;
  ASSERT_FALSE(good_files.empty());

  std::mt19937_64 rng(20261224);
  const auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const std::string run_id = entries.files[1].first.substr(5, 16);
  const std::vector<std::string> evil = {"runs/../../evil", "/tmp/evil_absolute_archive_test",
                                         "runs/" + run_id + "/../../../evil", "../evil",
                                         "runs/" + run_id + "/sub/run.h5", "runs/" + run_id + "/wetsim.lock",
                                         "runs/ABCDEF0123456789/run.h5", "store.sqlite/../x", ""};
  int crashes = 0, outside = 0, wrong = 0, accepted = 0;
  std::map<int, int> by_rc;
  const std::string fuzzed = dir + "/fuzzed.wsa";
  for (int i = 0; i < 1000; ++i) {
    std::string kind;
    if (i < 450) {  // flipped bits in the compressed file
      std::string b = good_bytes;
      const int flips = 1 + int(pick(8));
      for (int f = 0; f < flips; ++f) b[pick(b.size())] ^= char(1u << pick(8));
      std::ofstream(fuzzed, std::ios::binary) << b;
      kind = "flip";
    } else if (i < 650) {  // truncated
      std::ofstream(fuzzed, std::ios::binary) << good_bytes.substr(0, pick(good_bytes.size()));
      kind = "truncate";
    } else if (i < 800) {  // a manifest that lies: sizes, checksums, entries missing or added
      Entries e = entries;
      json& list = e.manifest["entries"];
      const std::size_t k = pick(list.size());
      switch (i % 5) {
        case 0: list[k]["size"] = list[k]["size"].get<std::uint64_t>() + 1 + pick(1000); break;
        case 1: list[k]["size"] = pick(list[k]["size"].get<std::uint64_t>() + 1); break;
        case 2: { std::string s = list[k]["sha256"]; s[pick(64)] = s[0] == 'a' ? 'b' : 'a'; list[k]["sha256"] = s; break; }
        case 3: list.erase(k); break;
        default: list.push_back({{"name", "runs/" + run_id + "/result.json2"}, {"size", 1}, {"sha256", std::string(64, '0')}});
      }
      write_entries(fuzzed, e);
      kind = "manifest";
    } else if (i < 930) {  // names that must never become paths, listed truthfully
      Entries e = entries;
      e.files[1 + pick(e.files.size() - 1)].first = evil[pick(evil.size())];
      write_entries(fuzzed, relisted(e));
      kind = "path";
    } else {  // a link or a folder in a file's place
      Entries e = relisted(entries);
      write_entries(fuzzed, e, int(1 + pick(e.files.size() - 1)), i % 2 ? AE_IFLNK : AE_IFDIR);
      kind = "link";
    }
    fs::remove_all(sandbox);
    fs::create_directories(sandbox);
    int status = 0;
    const pid_t p = spawn({kSweep, "--db", target_db, "restore", fuzzed}, true);
    waitpid(p, &status, 0);
    if (!WIFEXITED(status)) {
      ++crashes;
      ADD_FAILURE() << i << " " << kind << ": restore died of signal " << WTERMSIG(status);
      fs::copy_file(fuzzed, dir + "/crash_" + std::to_string(i) + ".wsa");
      continue;
    }
    const int rc = WEXITSTATUS(status);
    ++by_rc[rc];
    for (const std::string& f : files_under(sandbox))
      if (f.rfind("target/", 0) != 0) {
        ++outside;
        ADD_FAILURE() << i << " " << kind << ": wrote " << f << " outside the target";
      }
    if (fs::exists("/tmp/evil_absolute_archive_test")) {
      ++outside;
      ADD_FAILURE() << i << ": wrote the absolute path";
      fs::remove("/tmp/evil_absolute_archive_test");
    }
    if (rc == 0) {  // accepted (a flip in a field nothing depends on): then exactly the good store
      ++accepted;
      if (restored() != good_files || sh(sweep(target_db, "results moving --json")).output != good_results) {
        ++wrong;
        ADD_FAILURE() << i << " " << kind << ": accepted with other contents";
      }
    } else {
      EXPECT_TRUE(rc == 4 || rc == 2) << i << " " << kind << ": exit " << rc;
      for (const std::string& f : files_under(sandbox)) {
        ++wrong;
        ADD_FAILURE() << i << " " << kind << ": refused but left " << f;
      }
    }
  }
  EXPECT_EQ(crashes, 0);
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(by_rc[4], 900) << "exit 4 for the damaged ones";
  std::cout << "fuzzed restores: " << by_rc[4] << " refused (exit 4), " << by_rc[2] << " (exit 2), "
            << accepted << " accepted with the good contents\n";
}

}  // namespace
