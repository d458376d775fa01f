#include "archive/archive_command.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "archive/archive_error.h"
#include "archive/archive_format.h"
#include "archive/leftovers.h"
#include "archive/tar_stream.h"
#include "common/child_process.h"
#include "common/store_access.h"
#include "contract/checkpoint_header.h"
#include "contract/h5md_version.h"
#include "contract/result_document.h"
#include "contract/run_folder_files.h"
#include "driver/driver_lock.h"
#include "report/verify.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using wetstore::RunRecord;
using wetstore::RunState;

// What tells a file changed: its inode, size and modification time (ns).
struct FileMark {
  ino_t inode = 0;
  std::uint64_t size = 0;
  std::int64_t mtime_s = 0;
  long mtime_ns = 0;
  friend bool operator==(const FileMark&, const FileMark&) = default;
};

std::optional<FileMark> mark_of(const fs::path& p) {
  struct stat st {};
  if (::stat(p.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::nullopt;
  return FileMark{st.st_ino, static_cast<std::uint64_t>(st.st_size), st.st_mtim.tv_sec,
                  st.st_mtim.tv_nsec};
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// The files of a folder that the archive carries for a run in `state`: checkpoints first,
// then run.h5, then the rest, so that a copy of a live run never pairs a checkpoint with a
// run.h5 older than it.
std::vector<std::string> carried_in(const fs::path& dir, RunState state) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (e.is_regular_file(ec) && carried_file(state, n)) names.push_back(n);
  }
  if (ec) throw ArchiveError(fmt::format("{}: cannot list: {}", dir.string(), ec.message()));
  const auto rank = [](const std::string& n) {
    if (n == wetcontract::kPreviousCheckpointFile) return 0;
    if (n == wetcontract::kCheckpointFile) return 1;
    if (n == wetcontract::kContinuationFile) return 2;
    if (n == wetcontract::kRunFile) return 3;
    return 4;
  };
  std::sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) {
    return std::pair(rank(a), a) < std::pair(rank(b), b);
  });
  return names;
}


// A copy of a live run folder's carried files in `stage` that no write crossed: each file's
// mark the same before and after its copy. Returns the marks (of the originals) by name.
std::map<std::string, FileMark> stable_copy(const fs::path& dir, RunState state,
                                            const fs::path& stage, const std::string& run_id) {
  for (int attempt = 0; attempt < 20; ++attempt) {
    fs::remove_all(stage);
    fs::create_directories(stage);
    std::map<std::string, FileMark> marks;
    bool stable = true;
    for (const std::string& n : carried_in(dir, state)) {
      const auto before = mark_of(dir / n);
      if (!before) continue;  // gone meanwhile (a checkpoint rotated away)
      std::error_code ec;
      fs::copy_file(dir / n, stage / n, fs::copy_options::overwrite_existing, ec);
      const auto after = mark_of(dir / n);
      if (ec && after) {
        throw ArchiveError(fmt::format("{}: cannot copy to {}: {}", (dir / n).string(),
                                       (stage / n).string(), ec.message()));
      }
      if (ec || !after || !(*before == *after)) {
        stable = false;
        break;
      }
      marks[n] = *before;
    }
    if (stable) return marks;
    ::usleep(200000);  // a checkpoint or an append is being written: let it end
  }
  throw ArchiveError(fmt::format("run {}: its folder {} kept changing while it was copied", run_id,
                                 dir.string()));
}

struct Totals {
  std::uint64_t folder_bytes = 0, carried_bytes = 0;
  int runs = 0, files = 0, live = 0, stripped = 0;
};

class ArchiveBuilder {
 public:
  ArchiveBuilder(const ArchiveOptions& o, const fs::path& final_path)
      : o_(o), final_(final_path) {
    const std::string tag = fmt::format(".{}", ::getpid());
    tmp_ = final_.string() + ".tmp" + tag;
    stage_ = final_.string() + ".stage" + tag;
  }
  ~ArchiveBuilder() {
    std::error_code ec;
    if (fd_ >= 0) ::close(fd_);
    if (!done_) fs::remove(tmp_, ec);
    fs::remove_all(stage_, ec);
    if (!scratch_.empty()) fs::remove_all(scratch_, ec);
  }

  void build(wetstore::Store& source, std::ostream& out) {
    fs::create_directories(stage_);
    scratch_ = store_scratch(source.path(), "archive");
    fs::create_directories(scratch_);
    const fs::path snapshot = scratch_ / kArchiveStoreEntry;
    source.snapshot_studies(o_.studies, snapshot.string());
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) throw ArchiveError(fmt::format("{}: cannot create: {}", tmp_.string(), std::strerror(errno)));
    TarWriter tar(fd_, final_.string());
    add(tar, kArchiveStoreEntry, snapshot, false);

    Manifest& m = manifest_;
    m.created_at = utc_now();
    m.host = host_name();
    m.wetsweep_version = o_.version;
    m.source_store = fs::absolute(source.path()).string();
    m.source_runs_folder = source.runs_folder();
    m.studies = o_.studies;
    m.without_snapshots = o_.without_snapshots;
    m.store_schema = wetstore::kSchemaVersion;
    m.checkpoint_format = static_cast<int>(wetcontract::kCheckpointVersion);
    m.result_format = wetcontract::kResultFormat;
    m.h5md_version =
        fmt::format("{}.{}", wetcontract::kH5mdVersionMajor, wetcontract::kH5mdVersionMinor);

    const auto snap = wetstore::Store::open(snapshot.string());
    std::vector<RunRecord> runs = snap->runs(std::nullopt);
    std::sort(runs.begin(), runs.end(),
              [](const RunRecord& a, const RunRecord& b) { return a.run_id < b.run_id; });
    std::set<int> spec_versions;
    const fs::path root = source.runs_folder();
    for (const RunRecord& r : runs) {
      const auto spec = nlohmann::json::parse(r.spec_json, nullptr, false);
      if (spec.is_object() && spec.contains("spec_version") && spec["spec_version"].is_number_integer())
        spec_versions.insert(spec["spec_version"].get<int>());
      add_run(tar, *snap, r, root / r.run_id);
    }
    m.spec_versions.assign(spec_versions.begin(), spec_versions.end());
    // The manifest last: every entry's size and checksum, known now.
    tar.add_bytes(kArchiveManifestEntry, to_json(m).dump(1) + "\n");
    tar.finish();
    if (::fsync(fd_) != 0)
      throw ArchiveError(fmt::format("{}: cannot sync: {}", tmp_.string(), std::strerror(errno)));
    if (::close(std::exchange(fd_, -1)) != 0)
      throw ArchiveError(fmt::format("{}: cannot close: {}", tmp_.string(), std::strerror(errno)));
    std::error_code ec;
    fs::rename(tmp_, final_, ec);
    if (ec) throw ArchiveError(fmt::format("{}: cannot rename to {}: {}", tmp_.string(), final_.string(), ec.message()));
    done_ = true;
    sync_folder(final_.parent_path());
    const auto size = fs::file_size(final_);
    out << fmt::format(
        "wetsweep: archived {} ({} runs with files, {} of them unfinished; {} files, {:.1f} MB "
        "carried of {:.1f} MB in their folders{}) into {}: {:.1f} MB\n",
        fmt::join(o_.studies, ", "), totals_.runs, totals_.live, totals_.files,
        totals_.carried_bytes / 1e6, totals_.folder_bytes / 1e6,
        totals_.stripped > 0 ? fmt::format("; {} run.h5 without snapshots", totals_.stripped) : "",
        final_.string(), size / 1e6);
  }

 private:
  void add(TarWriter& tar, const std::string& name, const fs::path& file, bool stripped,
           std::optional<FileMark> mark = std::nullopt) {
    const auto now = mark_of(file);
    if (!now) throw ArchiveError(fmt::format("{}: gone while archived", file.string()));
    const FileMark m = mark.value_or(*now);
    const EntryDigest d = tar.add_file(name, file.string(), now->size, m.mtime_s, m.mtime_ns);
    const auto after = mark_of(file);
    if (!after || !(*after == *now))
      throw ArchiveError(fmt::format("{}: changed while archived", file.string()));
    manifest_.entries.push_back({name, d.size, d.sha256, stripped});
    totals_.carried_bytes += d.size;
  }

  void add_run(TarWriter& tar, const wetstore::Store& snap, const RunRecord& r, const fs::path& dir) {
    // A pending run has no files to carry (one its driver started after the snapshot starts
    // afresh on the other side), and a run without a folder none either.
    if (r.state == RunState::kPending || !fs::is_directory(dir)) return;
    ++totals_.runs;
    count_folder(dir);
    const bool finished = r.state == RunState::kDone || r.state == RunState::kFailed;
    if (finished) {
      if (const std::string p = run_folder_problem(snap, r, dir, o_.wetsim); !p.empty())
        throw ArchiveError(fmt::format("run {}: its folder does not verify, so it is not archived: {}",
                                       r.run_id, p));
      for (const std::string& n : carried_in(dir, r.state)) {
        // Without snapshots, a done run leaves its continuation state behind too (it is a
        // whole packing): a bisection extension of it then runs from the beginning, which
        // ends in the same bits (wetsim run --continue-from), at the cost of the trial's time.
        const bool thin = o_.without_snapshots && r.state == RunState::kDone;
        if (thin && n == wetcontract::kContinuationFile) continue;
        if (thin && n == wetcontract::kRunFile) {
          add_stripped(tar, r, dir);
        } else {
          add(tar, run_entry_name(r.run_id, n), dir / n, false);
        }
        ++totals_.files;
      }
      return;
    }
    // Unfinished: a worker may be writing it now.
    ++totals_.live;
    const fs::path copy = stage_ / r.run_id;
    const auto marks = stable_copy(dir, r.state, copy, r.run_id);
    if (const std::string p = run_folder_problem(snap, r, copy, o_.wetsim); !p.empty())
      throw ArchiveError(fmt::format("run {}: its folder does not verify, so it is not archived: {}",
                                     r.run_id, p));
    for (const auto& [n, mark] : marks) {
      add(tar, run_entry_name(r.run_id, n), copy / n, false, mark);
      ++totals_.files;
    }
    fs::remove_all(copy);
  }

  // The folder's bytes as it is now (an unfinished one's after its copy was taken).
  void count_folder(const fs::path& dir) {
    std::error_code ec;
    for (const auto& e : fs::recursive_directory_iterator(dir, ec))
      if (e.is_regular_file(ec)) totals_.folder_bytes += e.file_size(ec);
  }

  void add_stripped(TarWriter& tar, const RunRecord& r, const fs::path& dir) {
    const fs::path thin = stage_ / (r.run_id + ".run.h5");
    const CommandOutput o =
        run_command({o_.wetsim, "strip", (dir / wetcontract::kRunFile).string(), "--out", thin.string()}, 600);
    if (!o.ok()) throw ArchiveError(fmt::format("run {}: {}", r.run_id, o.failure("wetsim strip")));
    add(tar, run_entry_name(r.run_id, wetcontract::kRunFile), thin, true, mark_of(dir / wetcontract::kRunFile));
    fs::remove(thin);
    ++totals_.stripped;
  }

  const ArchiveOptions& o_;
  fs::path final_, tmp_, stage_;
  fs::path scratch_;  // beside the source store: the snapshot (store_scratch)
  int fd_ = -1;
  bool done_ = false;
  Manifest manifest_;
  Totals totals_;
};

}  // namespace

int write_archive(const ArchiveOptions& o, std::ostream& out) {
  auto source = open_existing(o.db);
  for (const std::string& s : o.studies) study_or_throw(*source, s);
  const fs::path final_path = fs::absolute(o.out);
  if (fs::is_directory(final_path))
    throw ArchiveError(fmt::format("--out {}: a folder (name the archive file)", o.out));
  if (!fs::is_directory(final_path.parent_path()))
    throw ArchiveError(fmt::format("--out {}: no folder {}", o.out, final_path.parent_path().string()));
  const std::string stem = final_path.filename().string();
  remove_dead_leftovers(final_path.parent_path(), {stem + ".tmp.", stem + ".stage."});
  ArchiveBuilder b(o, final_path);
  b.build(*source, out);
  return 0;
}

}  // namespace wetsweep
