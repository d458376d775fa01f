#include "io/folder_lock.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstring>
#include <ctime>
#include <iostream>

#include "contract/run_folder_files.h"
#include "io/file_util.h"

namespace wetsim {

namespace {
std::string me() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return fmt::format("wetsim pid {} on host {} since unix time {}", ::getpid(), host,
                     static_cast<long long>(std::time(nullptr)));
}
}  // namespace

FolderLock::FolderLock(const std::string& dir)
    : lock_(dir + "/" + wetcontract::kWorkerLockFile, me()) {
  using State = wetcontract::FileLock::State;
  const std::string path = dir + "/" + wetcontract::kWorkerLockFile;
  switch (lock_.state()) {
    case State::kHeld:
      return;
    case State::kCannotOpen:
      throw IoError(fmt::format("{}: cannot open: {}", path, std::strerror(lock_.error())));
    case State::kBusy:
      throw IoError(
          fmt::format("{}: another wetsim works in this run folder ({}); two would ruin it", dir,
                      lock_.other_holder().empty() ? "holder unknown" : lock_.other_holder()));
    case State::kUnsupported:
      std::cerr << fmt::format(
          "wetsim: {}: no lock on this file system ({}); make sure no other wetsim runs in this "
          "folder\n",
          path, std::strerror(lock_.error()));
      return;
  }
}

}  // namespace wetsim
