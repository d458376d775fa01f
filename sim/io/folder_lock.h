// One wetsim per run folder: an exclusive flock on DIR/wetsim.lock, taken before anything in
// the folder is read or written and held until the process ends (the kernel drops it on any
// death, kill -9 included, so it is never stale). Two workers in one folder, a driver's and a
// hand-started one, or two drivers' after a mix-up, would interleave checkpoints and rows.
// A file system without flock (some Lustre mounts) gets a warning, not a refusal.
#pragma once

#include <string>

#include "contract/file_lock.h"

namespace wetsim {

class FolderLock {
 public:
  explicit FolderLock(const std::string& dir);  // throws IoError naming the holder

 private:
  wetcontract::FileLock lock_;
};

}  // namespace wetsim
