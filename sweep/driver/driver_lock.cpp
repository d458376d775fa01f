#include "driver/driver_lock.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>

namespace wetsweep {

std::string host_name() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown-host";
  return buf;
}

namespace {
std::string me() {
  const std::time_t now = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  return fmt::format("wetsweep pid {} on host {} since {}", ::getpid(), host_name(), when);
}
}  // namespace

std::string store_folder_problem(const std::string& db_path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path folder = fs::absolute(db_path, ec).parent_path();
  while (!folder.empty() && !fs::exists(folder, ec) && folder != folder.parent_path()) {
    folder = folder.parent_path();
  }
  if (::access(folder.c_str(), W_OK | X_OK) == 0) return "";
  return fmt::format("the store {}: its folder {} is not writable ({}); give --db a path in a "
                     "folder you can write",
                     db_path, folder.string(), std::strerror(errno));
}

DriverLock::DriverLock(const std::string& db_path) : lock_(db_path + ".lock", me()) {
  using State = wetcontract::FileLock::State;
  switch (lock_.state()) {
    case State::kHeld:
      return;
    case State::kCannotOpen: {
      const std::string folder = store_folder_problem(db_path);
      throw LockError(folder.empty() ? fmt::format("{}.lock: cannot open: {}", db_path,
                                                   std::strerror(lock_.error()))
                                     : folder);
    }
    case State::kBusy:
      throw LockError(fmt::format(
          "the store {} is in use by another driver ({}); wait for it to finish or stop it "
          "(Ctrl-C / kill PID) and run wetsweep resume",
          db_path, lock_.other_holder().empty() ? "unknown" : lock_.other_holder()));
    case State::kUnsupported:
      // The driver is the store's only writer; without a lock that cannot be promised.
      throw LockError(
          fmt::format("{}.lock: no lock on this file system ({}); keep the store on a local disk "
                      "(--runs puts the run folders on the shared one)",
                      db_path, std::strerror(lock_.error())));
  }
}

}  // namespace wetsweep
