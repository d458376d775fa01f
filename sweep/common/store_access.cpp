#include "common/store_access.h"

#include <fmt/format.h>

#include <filesystem>

#include "contract/nearest_word.h"

namespace wetsweep {

std::unique_ptr<wetstore::Store> open_existing(const std::string& db) {
  if (!std::filesystem::exists(db))
    throw NotFound(db + ": no such store (wetsweep launch STUDY.json makes one)");
  return wetstore::Store::open(db);
}

std::int64_t study_or_throw(const wetstore::Store& s, const std::string& name) {
  const auto id = s.study_id(name);
  if (!id) {
    const std::vector<std::string> names = s.study_names();
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw NotFound(fmt::format("{}: no study named '{}'{} (studies: {})", s.path(), name,
                               wetcontract::did_you_mean(name, names),
                               known.empty() ? "none" : known));
  }
  return *id;
}

std::string run_id_or_throw(const wetstore::Store& store, const std::string& prefix) {
  std::vector<std::string> ids, matches;
  for (const auto& r : store.runs(std::nullopt)) {
    ids.push_back(r.run_id);
    if (r.run_id.rfind(prefix, 0) == 0) matches.push_back(r.run_id);
  }
  if (matches.size() == 1) return matches.front();
  if (matches.empty()) {
    throw NotFound(fmt::format("{}: no run {}{}", store.path(), prefix,
                               wetcontract::did_you_mean(prefix, ids)));
  }
  throw NotFound(fmt::format("{}: {} runs start with {} ({}, ...): give more digits", store.path(),
                             matches.size(), prefix, matches.front()));
}

void check_runs_folder(const std::string& db, const std::string& runs) {
  if (runs.empty()) return;
  const auto store = open_existing(db);
  const std::filesystem::path kept = std::filesystem::path(store->runs_folder()).lexically_normal();
  const std::filesystem::path given = std::filesystem::absolute(runs).lexically_normal();
  if (kept != given)
    throw NotFound(fmt::format(
        "--runs {}: the store {} keeps its run folders in {} (a report reads them there)", runs,
        db, kept.string()));
}

std::vector<std::string> studies_or_throw(const wetstore::Store& s,
                                          const std::optional<std::string>& name) {
  if (name) {
    study_or_throw(s, *name);
    return {*name};
  }
  std::vector<std::string> names = s.study_names();
  if (names.empty())
    throw NotFound(s.path() + ": holds no study (wetsweep launch STUDY.json registers one)");
  return names;
}

}  // namespace wetsweep
