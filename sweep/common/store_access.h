// How the read-only commands (status, results, verify, ...) open a store and find a study:
// a missing store or an unknown study is an error naming it (and the studies there are).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "run_store.h"
#include "study/study.h"

namespace wetsweep {

// What a command was asked about does not exist (a store, a study, a run): bad input, exit 2,
// like every other study error.
class NotFound : public StudyError {
 public:
  using StudyError::StudyError;
};

// Throws NotFound naming the path.
std::unique_ptr<wetstore::Store> open_existing(const std::string& db);
// Throws NotFound naming the store, the studies there and the nearest name.
std::int64_t study_or_throw(const wetstore::Store& s, const std::string& name);
// The one run whose id is or starts with `prefix` (as the log and status print 8 digits);
// NotFound naming the nearest id, or the ambiguity.
std::string run_id_or_throw(const wetstore::Store& store, const std::string& prefix);
// A report reads the run folders where the store keeps them: `--runs` elsewhere is refused by
// name (a report never writes the store, so it cannot record another place).
void check_runs_folder(const std::string& db, const std::string& runs);
// Every study of the store, or only `name`; NotFound when there is none to report on.
std::vector<std::string> studies_or_throw(const wetstore::Store& s,
                                          const std::optional<std::string>& name);

}  // namespace wetsweep
