#include "archive/restore_command.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "archive/archive_error.h"
#include "archive/archive_format.h"
#include "archive/leftovers.h"
#include "archive/sha256.h"
#include "archive/tar_stream.h"
#include "contract/checkpoint_header.h"
#include "contract/result_document.h"
#include "contract/run_folder_files.h"
#include "driver/driver_lock.h"
#include "driver/ingest.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using wetstore::RunState;

// Step 1: the whole archive read once, nothing written: every entry checked by name and type,
// hashed, and compared with the manifest, which must come last.
Manifest verify_archive(const std::string& path) {
  TarReader tar(path);
  std::vector<ManifestEntry> seen;
  std::set<std::string> names;
  std::string manifest_text;
  bool manifest_seen = false;
  TarEntry e;
  while (tar.next(e)) {
    if (manifest_seen)
      throw ArchiveError(fmt::format("{}: entry {} after the manifest", path, e.name));
    const auto name = parse_entry_name(e.name);
    if (!name)
      throw ArchiveError(fmt::format("{}: entry {}: not an entry of a wetsweep archive", path, e.name));
    if (!e.regular) throw ArchiveError(fmt::format("{}: entry {}: not a plain file", path, e.name));
    if (!names.insert(e.name).second)
      throw ArchiveError(fmt::format("{}: entry {} appears twice", path, e.name));
    if (name->kind == EntryName::Kind::kManifest) {
      if (e.size < 0 || static_cast<std::uint64_t>(e.size) > kMaxManifestBytes)
        throw ArchiveError(fmt::format("{}: entry {}: size {} out of bounds", path, e.name, e.size));
      tar.read([&](const char* p, std::size_t n) {
        if (manifest_text.size() + n > kMaxManifestBytes)
          throw ArchiveError(fmt::format("{}: entry {}: longer than its header says", path, e.name));
        manifest_text.append(p, n);
      });
      manifest_seen = true;
      continue;
    }
    const EntryDigest d = tar.read([](const char*, std::size_t) {});
    if (e.size >= 0 && static_cast<std::uint64_t>(e.size) != d.size)
      throw ArchiveError(fmt::format("{}: entry {}: {} bytes, its header says {}", path, e.name, d.size, e.size));
    seen.push_back({e.name, d.size, d.sha256, false});
  }
  if (!manifest_seen)
    throw ArchiveError(fmt::format("{}: no {} (truncated?) after entry {}", path, kArchiveManifestEntry,
                                   seen.empty() ? "(none)" : seen.back().name));
  Manifest m = manifest_from(manifest_text, path);
  if (m.entries.size() != seen.size()) {
    std::set<std::string> listed;
    for (const ManifestEntry& me : m.entries) listed.insert(me.name);
    for (const ManifestEntry& s : seen)
      if (!listed.contains(s.name))
        throw ArchiveError(fmt::format("{}: entry {}: not in the manifest", path, s.name));
    for (const ManifestEntry& me : m.entries)
      if (!names.contains(me.name))
        throw ArchiveError(fmt::format("{}: entry {}: in the manifest, not in the archive", path, me.name));
    throw ArchiveError(fmt::format("{}: the manifest lists {} entries, the archive holds {}", path,
                                   m.entries.size(), seen.size()));
  }
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const ManifestEntry& want = m.entries[i];
    const ManifestEntry& got = seen[i];
    if (want.name != got.name)
      throw ArchiveError(fmt::format("{}: entry {}: the manifest lists {} in its place", path, got.name, want.name));
    if (want.size != got.size)
      throw ArchiveError(fmt::format("{}: entry {}: {} bytes, the manifest says {}", path, got.name, got.size, want.size));
    if (want.sha256 != got.sha256)
      throw ArchiveError(fmt::format("{}: entry {}: its SHA-256 is not the manifest's (damaged)", path, got.name));
  }
  if (seen.empty() || seen.front().name != kArchiveStoreEntry)
    throw ArchiveError(fmt::format("{}: the first entry is not {}", path, kArchiveStoreEntry));
  if (m.store_schema < 1 || m.store_schema > wetstore::kSchemaVersion)
    throw ArchiveError(fmt::format("{}: store schema {}, this wetsweep reads 1 to {} (a newer wetsweep made it)",
                                   path, m.store_schema, wetstore::kSchemaVersion));
  if (m.checkpoint_format > static_cast<int>(wetcontract::kCheckpointVersion) ||
      m.result_format > wetcontract::kResultFormat)
    throw ArchiveError(fmt::format("{}: checkpoint format {} and result format {}: newer than this "
                                   "build's ({}, {})",
                                   path, m.checkpoint_format, m.result_format,
                                   wetcontract::kCheckpointVersion, wetcontract::kResultFormat));
  return m;
}

// A file written whole, checked as it streams, with the entry's modification time.
class StagedFile {
 public:
  StagedFile(const fs::path& path, const std::string& entry) : path_(path), entry_(entry) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("cannot create");
  }
  ~StagedFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  void write(const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) fail("cannot write");
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  void close(std::int64_t mtime_s, long mtime_ns) {
    if (::fsync(fd_) != 0) fail("cannot sync");
    const timespec times[2] = {{mtime_s, mtime_ns}, {mtime_s, mtime_ns}};
    ::futimens(fd_, times);
    if (::close(std::exchange(fd_, -1)) != 0) fail("cannot close");
  }

 private:
  [[noreturn]] void fail(const char* what) {
    throw ArchiveError(fmt::format("{}: {} (restoring entry {}): {}", path_.string(), what, entry_,
                                   std::strerror(errno)));
  }
  fs::path path_;
  std::string entry_;
  int fd_ = -1;
};

// The runs folder this restore writes to: --runs, else the store's. A store that keeps its
// folders elsewhere (or holds runs beside itself) refuses another place, before anything.
fs::path runs_root(const wetstore::Store& store, const std::string& given) {
  const fs::path kept = fs::path(store.runs_folder()).lexically_normal();
  if (given.empty()) return kept;
  const fs::path wanted = fs::absolute(given).lexically_normal();
  if (wanted != kept && (store.setting("runs_folder") || !store.runs(std::nullopt).empty()))
    throw RestoreConflict(fmt::format("--runs {}: the store {} keeps its run folders in {}", given,
                                      store.path(), kept.string()));
  return wanted;
}

struct Placement {
  // What this restore created, removed again if it fails; the scratch folder (the snapshot,
  // beside the store) always.
  fs::path staging, scratch;
  std::vector<fs::path> placed;
  std::vector<fs::path> created_store_files;
  bool committed = false;
  ~Placement() {
    std::error_code ec;
    if (!scratch.empty()) fs::remove_all(scratch, ec);
    if (committed) {
      fs::remove_all(staging, ec);
      return;
    }
    for (const fs::path& p : placed) fs::remove_all(p, ec);
    fs::remove_all(staging, ec);
    for (const fs::path& p : created_store_files) fs::remove(p, ec);
  }
};

}  // namespace

int restore_archive(const RestoreOptions& o, std::ostream& out) {
  if (!fs::is_regular_file(o.archive))
    throw ArchiveError(fmt::format("{}: no such archive file", o.archive));
  const Manifest manifest = verify_archive(o.archive);

  Placement place;
  const fs::path db = fs::absolute(o.db);
  if (!fs::exists(db)) {
    if (!db.parent_path().empty()) fs::create_directories(db.parent_path());
    for (const char* suffix : {"", "-wal", "-shm", ".lock"})
      place.created_store_files.push_back(db.string() + suffix);
  }
  // As a driver: no other driver may write the store or its run folders meanwhile.
  const DriverLock lock(db.string());
  auto store = wetstore::Store::open(db.string());
  const fs::path root = runs_root(*store, o.runs_folder);
  fs::create_directories(root);
  remove_dead_leftovers(root, {".restore."});  // of a restore killed earlier
  place.staging = root / fmt::format(".restore.{}", ::getpid());
  fs::remove_all(place.staging);
  fs::create_directories(place.staging);

  place.scratch = store_scratch(db, "restore");
  fs::create_directories(place.scratch);
  // Step 3's streaming, checked again entry by entry against the verified manifest (the file
  // may have changed since step 1).
  std::map<std::string, std::map<std::string, std::string>> run_files;  // run -> file -> sha256
  {
    TarReader tar(o.archive);
    TarEntry e;
    std::size_t i = 0;
    while (tar.next(e)) {
      const auto name = parse_entry_name(e.name);
      if (!name || !e.regular || i >= manifest.entries.size() + 1)
        throw ArchiveError(fmt::format("{}: entry {}: changed since it was verified", o.archive, e.name));
      if (name->kind == EntryName::Kind::kManifest) {
        tar.read([](const char*, std::size_t) {});
        continue;
      }
      const ManifestEntry& want = manifest.entries[i++];
      fs::path target;
      if (name->kind == EntryName::Kind::kStore) {
        target = place.scratch / kArchiveStoreEntry;
      } else {
        const fs::path dir = place.staging / name->run_id;
        fs::create_directories(dir);
        target = dir / name->file;
        run_files[name->run_id][name->file] = want.sha256;
      }
      StagedFile f(target, e.name);
      const EntryDigest d = tar.read([&](const char* p, std::size_t n) { f.write(p, n); });
      if (want.name != e.name || d.size != want.size || d.sha256 != want.sha256)
        throw ArchiveError(fmt::format("{}: entry {}: changed since it was verified", o.archive, e.name));
      f.close(e.mtime_s, e.mtime_ns);
    }
    if (i != manifest.entries.size())
      throw ArchiveError(fmt::format("{}: changed since it was verified", o.archive));
  }
  const fs::path snapshot = place.scratch / kArchiveStoreEntry;
  {
    // An older schema is migrated here. Every run folder in the archive must be a run of its
    // store: files of no run would land in the runs folder with nothing to account for them.
    const auto snap = wetstore::Store::open(snapshot.string());
    std::set<std::string> in_store;
    for (const wetstore::RunRecord& r : snap->runs(std::nullopt)) in_store.insert(r.run_id);
    for (const auto& [run, files] : run_files)
      if (!in_store.contains(run))
        throw ArchiveError(fmt::format("{}: entry {}: run {} is not in the archive's store",
                                       o.archive, run_entry_name(run, files.begin()->first), run));
  }

  // Step 2: what the target holds already.
  std::vector<std::string> problems = store->import_problems(snapshot.string());
  const std::vector<std::string> known = store->snapshot_runs_known(snapshot.string());
  const std::set<std::string> known_set(known.begin(), known.end());
  std::vector<std::string> to_place;
  int refilled = 0;  // runs the target holds whose folder was gone
  for (const auto& [run, files] : run_files) {
    const fs::path there = root / run;
    // No folder: placed. For a run the target store holds already, import_problems has
    // checked that its rows are the archive's (same state, same result), so its files are the
    // ones that belong there: the folder a scratch purge took comes back.
    if (!fs::exists(there)) {
      if (known_set.contains(run)) ++refilled;
      to_place.push_back(run);
      continue;
    }
    for (const auto& [file, sha] : files) {
      if (!fs::is_regular_file(there / file) || sha256_of_file((there / file).string()) != sha) {
        problems.push_back(fmt::format("run {}: {} in the target holds other bytes than the archive's",
                                       run, (there / file).string()));
        break;
      }
    }
  }
  if (!problems.empty()) {
    std::string all;
    for (std::size_t k = 0; k < problems.size() && k < 10; ++k) all += "\n  " + problems[k];
    if (problems.size() > 10) all += fmt::format("\n  ... and {} more", problems.size() - 10);
    throw RestoreConflict(fmt::format("{}: cannot restore into {} (nothing was written):{}", o.archive,
                                      db.string(), all));
  }

  for (const std::string& run : to_place) {
    std::error_code ec;
    fs::rename(place.staging / run, root / run, ec);
    if (ec)
      throw ArchiveError(fmt::format("{}: cannot place run folder {}: {}", o.archive, (root / run).string(),
                                     ec.message()));
    place.placed.push_back(root / run);
  }
  sync_folder(root);

  wetstore::Store::ImportSummary summary;
  int ingested = 0;
  const std::string note = fmt::format("archived while running (archive of {} on {}); restored",
                                       manifest.created_at, manifest.host);
  const auto keep_runs_in =
      o.runs_folder.empty() ? std::nullopt : std::optional<std::string>(root.string());
  summary = store->import_studies(snapshot.string(), note, keep_runs_in,
                                  [&](const wetstore::Store::ImportSummary& s) {
    const std::set<std::string> interrupted(s.runs_interrupted.begin(), s.runs_interrupted.end());
    for (const std::string& id : s.runs_added) {
      const fs::path dir = root / id;
      const auto r = store->run(id);
      if (!r) continue;
      // One that ended after the snapshot was taken: its result came along; book it.
      if (interrupted.contains(id) && fs::exists(dir / wetcontract::kResultFile)) {
        ingest(*store, *r, dir);
        ++ingested;
      } else if (r->state == RunState::kDone) {
        if (auto row = store->result(id)) store->set_result_stamp(id, result_stamp(*row, dir));
      }
    }
  });
  place.committed = true;

  out << fmt::format(
      "wetsweep: restored {} from {} (made {} on {}) into {}: {} new, {} merged; {} runs added "
      "({} to resume{}), {} already there{}; run folders in {}\n",
      fmt::join(manifest.studies, ", "), o.archive, manifest.created_at, manifest.host, db.string(),
      summary.studies_added, static_cast<int>(summary.studies.size()) - summary.studies_added,
      summary.runs_added.size(), summary.runs_interrupted.size() - ingested,
      ingested > 0 ? fmt::format(", {} ended meanwhile and booked", ingested) : "", summary.runs_skipped,
      refilled > 0 ? fmt::format(" ({} of them had lost their folder: put back)", refilled) : "",
      root.string());
  return 0;
}

}  // namespace wetsweep
