// The one lock of the project, for a run folder (wetsim, DIR/wetsim.lock) and for a store (the
// driver, DB.lock): an exclusive flock on a file, held while the object lives. The kernel drops
// it when the process dies, kill -9 included, so a lock is never stale; the file names its
// holder, so that a refusal can say who holds it. Each side words its own refusal.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <string>

namespace wetcontract {

class FileLock {
 public:
  enum class State {
    kHeld,         // ours; the file now names `holder`
    kBusy,         // another process holds it: other_holder() says who (as it wrote itself)
    kUnsupported,  // the file system has no flock (some Lustre mounts): error() says why
    kCannotOpen,   // the file could not be opened or created: error() says why
  };

  FileLock(const std::string& path, const std::string& holder) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      error_ = errno;
      state_ = State::kCannotOpen;
      return;
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      error_ = errno;
      if (error_ == EWOULDBLOCK) {
        char text[512] = {};
        const ssize_t n = ::pread(fd_, text, sizeof text - 1, 0);
        other_.assign(text, n > 0 ? static_cast<std::size_t>(n) : 0);
        while (!other_.empty() && (other_.back() == '\n' || other_.back() == ' ')) {
          other_.pop_back();
        }
        state_ = State::kBusy;
        ::close(fd_);
        fd_ = -1;
      } else {
        state_ = State::kUnsupported;  // the fd stays open: nothing to hold, nothing to leak
      }
      return;
    }
    state_ = State::kHeld;
    const std::string line = holder + "\n";
    if (::ftruncate(fd_, 0) == 0) {
      [[maybe_unused]] const ssize_t w = ::pwrite(fd_, line.data(), line.size(), 0);
    }
  }
  ~FileLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the flock
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  State state() const { return state_; }
  const std::string& other_holder() const { return other_; }
  int error() const { return error_; }

 private:
  int fd_ = -1;
  State state_ = State::kCannotOpen;
  int error_ = 0;
  std::string other_;
};

}  // namespace wetcontract
