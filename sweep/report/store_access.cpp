#include "report/store_access.h"

#include <fmt/format.h>

#include <filesystem>

namespace wetsweep {

std::unique_ptr<wetstore::Store> open_existing(const std::string& db) {
  if (!std::filesystem::exists(db)) throw wetstore::StoreError(db + ": no such store");
  return wetstore::Store::open(db);
}

std::int64_t study_or_throw(const wetstore::Store& s, const std::string& name) {
  const auto id = s.study_id(name);
  if (!id) {
    std::string known;
    for (const auto& n : s.study_names()) known += (known.empty() ? "" : ", ") + n;
    throw wetstore::StoreError(fmt::format("{}: no study named '{}' (studies: {})", s.path(), name,
                                           known.empty() ? "none" : known));
  }
  return *id;
}

}  // namespace wetsweep
