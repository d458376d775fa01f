// The contract of a wetsweep archive (`wetsweep archive` writes it, `restore` reads it):
// a zstd-compressed pax tar whose entries are, in this order,
//   store.sqlite            the studies' rows, a store file of its own (schema in the manifest)
//   runs/<run id>/<file>    each run folder's files (which ones: carried_files)
//   manifest.json           last, since it holds every other entry's size and SHA-256, which
//                           are known only once the entry has streamed through
// Nothing else: no folders, links or other names; restore refuses any other entry by name and
// builds every path it writes from a checked run id and file name, never from the entry name.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "run_store.h"

namespace wetsweep {

inline constexpr int kArchiveFormat = 1;
inline constexpr const char* kArchiveStoreEntry = "store.sqlite";
inline constexpr const char* kArchiveManifestEntry = "manifest.json";
inline constexpr const char* kArchiveRunsPrefix = "runs/";
inline constexpr std::size_t kMaxManifestBytes = 256u << 20;  // read whole; 10^6 entries fit

// A checked entry name: the store, the manifest, or one file of one run.
struct EntryName {
  enum class Kind { kStore, kManifest, kRunFile } kind = Kind::kStore;
  std::string run_id, file;  // for kRunFile
};
// nullopt for anything but the three forms above with a 16-hex-digit run id and a file name
// of the run-folder contract (contract/run_folder_files.h) that an archive carries.
std::optional<EntryName> parse_entry_name(const std::string& name);
std::string run_entry_name(const std::string& run_id, const std::string& file);

// The files of a run folder that an archive carries, by the run's state in the snapshot: a
// done run its spec, request, run.h5, result.json, log and continuation state (a bisection
// extension starts from it), not its checkpoints; an unfinished one its checkpoints too (the
// newest and the one before), which resume needs; never the lock, temporary files or the
// Slurm script (it names the old machine's paths and is written anew at submission).
bool carried_file(wetstore::RunState state, const std::string& file);

struct ManifestEntry {
  std::string name;
  std::uint64_t size = 0;
  std::string sha256;
  bool without_snapshots = false;  // a run.h5 copied without its snapshot frames
  friend bool operator==(const ManifestEntry&, const ManifestEntry&) = default;
};

struct Manifest {
  int format = kArchiveFormat;
  std::string created_at;  // UTC, ISO 8601
  std::string host, wetsweep_version, source_store, source_runs_folder;
  std::vector<std::string> studies;
  bool without_snapshots = false;
  int store_schema = 0, checkpoint_format = 0, result_format = 0;
  std::vector<int> spec_versions;  // of the archived runs' specs
  std::string h5md_version;
  std::vector<ManifestEntry> entries;  // in archive order, the manifest itself not among them
};

nlohmann::json to_json(const Manifest& m);
// Throws ArchiveError naming `where` (the archive) and the member that is missing or wrong.
Manifest manifest_from(const std::string& text, const std::string& where);

}  // namespace wetsweep
