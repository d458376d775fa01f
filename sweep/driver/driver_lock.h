// One driver per store: an exclusive flock on DB.lock, held for the driver's lifetime. The
// kernel drops it when the process dies, kill -9 included, so a lock is never stale; the
// file records who holds it so the refusal can name the holder.
#pragma once

#include <stdexcept>
#include <string>

#include "contract/file_lock.h"

namespace wetsweep {

class LockError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DriverLock {
 public:
  explicit DriverLock(const std::string& db_path);  // throws LockError naming the holder

 private:
  wetcontract::FileLock lock_;
};

std::string host_name();

// "" when the store's folder (or, where it does not exist yet, the nearest folder above it,
// which launch would create it in) can be written; otherwise why not, naming that folder. The
// lock is the store's first write, so this is what a launch would meet first, and a dry run
// asks it too.
std::string store_folder_problem(const std::string& db_path);

}  // namespace wetsweep
