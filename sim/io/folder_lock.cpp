#include "io/folder_lock.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <iostream>

#include "contract/run_folder_files.h"
#include "io/file_util.h"

namespace wetsim {

FolderLock::FolderLock(const std::string& dir) {
  const std::string path = dir + "/" + wetcontract::kWorkerLockFile;
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err == EWOULDBLOCK) {
      char holder[200] = {};
      const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
      ::close(fd_);
      fd_ = -1;
      std::string who(holder, n > 0 ? static_cast<std::size_t>(n) : 0);
      while (!who.empty() && who.back() == '\n') who.pop_back();
      throw IoError(
          fmt::format("{}: another wetsim works in this run folder ({}); two would ruin it", dir,
                      who.empty() ? "holder unknown" : who));
    }
    std::cerr << fmt::format(
        "wetsim: {}: no lock on this file system ({}); make sure no other "
        "wetsim runs in this folder\n",
        path, std::strerror(err));
    return;
  }
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::string who = fmt::format("wetsim pid {} on host {} since unix time {}\n", ::getpid(),
                                      host, static_cast<long long>(std::time(nullptr)));
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t w = ::pwrite(fd_, who.data(), who.size(), 0);
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock
}

}  // namespace wetsim
