// The archive's errors. ArchiveError: the archive, a file going into it or coming out of it
// could not be read or written, or does not hold what the manifest says (exit 4, the entry or
// file named). RestoreConflict: the target holds a study or run the archive holds too, at
// another stage (exit 2, named; nothing written).
#pragma once

#include <stdexcept>

#include "study/study.h"

namespace wetsweep {

class ArchiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RestoreConflict : public StudyError {
 public:
  using StudyError::StudyError;
};

}  // namespace wetsweep
