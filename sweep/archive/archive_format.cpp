#include "archive/archive_format.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "archive/archive_error.h"
#include "contract/run_folder_files.h"

namespace wetsweep {
namespace {

using json = nlohmann::json;
using wetstore::RunState;

bool is_run_id(const std::string& s) {
  return s.size() == 16 &&
         std::all_of(s.begin(), s.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

// Every file an archive may carry, whatever the state; carried_file narrows it by state.
constexpr std::array kCarriable = {
    wetcontract::kRequestFile,         wetcontract::kSpecFile,       wetcontract::kProgressFile,
    wetcontract::kResultFile,          wetcontract::kRunFile,        wetcontract::kCheckpointFile,
    wetcontract::kPreviousCheckpointFile, wetcontract::kContinuationFile, wetcontract::kWorkerLog};

bool carriable(const std::string& file) {
  return std::find(kCarriable.begin(), kCarriable.end(), file) != kCarriable.end();
}

}  // namespace

std::optional<EntryName> parse_entry_name(const std::string& name) {
  if (name == kArchiveStoreEntry) return EntryName{EntryName::Kind::kStore, "", ""};
  if (name == kArchiveManifestEntry) return EntryName{EntryName::Kind::kManifest, "", ""};
  const std::string prefix = kArchiveRunsPrefix;
  if (name.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string rest = name.substr(prefix.size());
  const auto slash = rest.find('/');
  if (slash == std::string::npos) return std::nullopt;
  EntryName e{EntryName::Kind::kRunFile, rest.substr(0, slash), rest.substr(slash + 1)};
  if (!is_run_id(e.run_id) || !carriable(e.file)) return std::nullopt;
  return e;
}

std::string run_entry_name(const std::string& run_id, const std::string& file) {
  return kArchiveRunsPrefix + run_id + "/" + file;
}

bool carried_file(RunState state, const std::string& file) {
  if (!carriable(file)) return false;
  const bool checkpoint =
      file == wetcontract::kCheckpointFile || file == wetcontract::kPreviousCheckpointFile;
  if (state == RunState::kDone || state == RunState::kFailed) return !checkpoint;
  return true;
}

json to_json(const Manifest& m) {
  json entries = json::array();
  for (const ManifestEntry& e : m.entries) {
    json j = {{"name", e.name}, {"size", e.size}, {"sha256", e.sha256}};
    if (e.without_snapshots) j["without_snapshots"] = true;
    entries.push_back(j);
  }
  return {{"format", m.format},
          {"created_at", m.created_at},
          {"host", m.host},
          {"wetsweep", m.wetsweep_version},
          {"source", {{"store", m.source_store}, {"runs_folder", m.source_runs_folder}}},
          {"studies", m.studies},
          {"without_snapshots", m.without_snapshots},
          {"versions",
           {{"store_schema", m.store_schema},
            {"run_spec", m.spec_versions},
            {"checkpoint", m.checkpoint_format},
            {"result", m.result_format},
            {"h5md", m.h5md_version}}},
          {"entries", entries}};
}

Manifest manifest_from(const std::string& text, const std::string& where) {
  const json j = json::parse(text, nullptr, false);
  const auto bad = [&](const std::string& member, const std::string& why) {
    return ArchiveError(fmt::format("{}: {}: {}: {}", where, kArchiveManifestEntry, member, why));
  };
  if (j.is_discarded() || !j.is_object()) throw bad("(whole)", "not a JSON object");
  const auto get = [&](const json& o, const char* key, json::value_t type, const std::string& path) {
    if (!o.contains(key)) throw bad(path, "missing");
    const json& v = o.at(key);
    const bool ok = type == json::value_t::number_unsigned
                        ? v.is_number_unsigned()
                        : (type == json::value_t::number_integer ? v.is_number_integer()
                                                                 : v.type() == type);
    if (!ok) throw bad(path, fmt::format("not a {}", json(type).type_name()));
    return v;
  };
  Manifest m;
  m.format = get(j, "format", json::value_t::number_integer, "format").get<int>();
  if (m.format != kArchiveFormat)
    throw bad("format", fmt::format("{} (this wetsweep reads format {})", m.format, kArchiveFormat));
  m.created_at = get(j, "created_at", json::value_t::string, "created_at").get<std::string>();
  m.host = get(j, "host", json::value_t::string, "host").get<std::string>();
  m.wetsweep_version = get(j, "wetsweep", json::value_t::string, "wetsweep").get<std::string>();
  const json source = get(j, "source", json::value_t::object, "source");
  m.source_store = get(source, "store", json::value_t::string, "source.store").get<std::string>();
  m.source_runs_folder =
      get(source, "runs_folder", json::value_t::string, "source.runs_folder").get<std::string>();
  for (const json& s : get(j, "studies", json::value_t::array, "studies")) {
    if (!s.is_string()) throw bad("studies", "not a list of names");
    m.studies.push_back(s.get<std::string>());
  }
  m.without_snapshots =
      get(j, "without_snapshots", json::value_t::boolean, "without_snapshots").get<bool>();
  const json v = get(j, "versions", json::value_t::object, "versions");
  m.store_schema =
      get(v, "store_schema", json::value_t::number_integer, "versions.store_schema").get<int>();
  m.checkpoint_format =
      get(v, "checkpoint", json::value_t::number_integer, "versions.checkpoint").get<int>();
  m.result_format = get(v, "result", json::value_t::number_integer, "versions.result").get<int>();
  m.h5md_version = get(v, "h5md", json::value_t::string, "versions.h5md").get<std::string>();
  for (const json& s : get(v, "run_spec", json::value_t::array, "versions.run_spec")) {
    if (!s.is_number_integer()) throw bad("versions.run_spec", "not a list of integers");
    m.spec_versions.push_back(s.get<int>());
  }
  std::size_t i = 0;
  for (const json& e : get(j, "entries", json::value_t::array, "entries")) {
    const std::string at = fmt::format("entries[{}]", i++);
    if (!e.is_object()) throw bad(at, "not an object");
    ManifestEntry me;
    me.name = get(e, "name", json::value_t::string, at + ".name").get<std::string>();
    me.size = get(e, "size", json::value_t::number_unsigned, at + ".size").get<std::uint64_t>();
    me.sha256 = get(e, "sha256", json::value_t::string, at + ".sha256").get<std::string>();
    if (me.sha256.size() != 64) throw bad(at + ".sha256", "not 64 hex digits");
    if (e.contains("without_snapshots"))
      me.without_snapshots =
          get(e, "without_snapshots", json::value_t::boolean, at + ".without_snapshots").get<bool>();
    m.entries.push_back(std::move(me));
  }
  return m;
}

}  // namespace wetsweep
