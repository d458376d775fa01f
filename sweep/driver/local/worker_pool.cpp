#include "driver/local/worker_pool.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sched.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace wetsweep {
namespace {

std::vector<int> affinity_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cores;
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      if (CPU_ISSET(c, &set)) cores.push_back(c);
    }
  }
  if (cores.empty()) cores.push_back(-1);  // unknown: one slot, unpinned
  return cores;
}

}  // namespace

int WorkerPool::usable_cores() { return static_cast<int>(affinity_cores().size()); }

WorkerPool::WorkerPool(int jobs, bool die_with_me) : die_with_me_(die_with_me) {
  ::signal(SIGCHLD, SIG_DFL);
  const std::vector<int> mine = affinity_cores();
  const int n = jobs > 0 ? jobs : static_cast<int>(mine.size());
  for (int k = 0; k < n; ++k) {
    // More jobs than cores: the extra slots are not pinned (the kernel balances them).
    cores_.push_back(n <= static_cast<int>(mine.size()) ? mine[k] : -1);
  }
  slot_.assign(cores_.size(), 0);
}

int WorkerPool::active() const {
  int n = 0;
  for (pid_t p : slot_) n += p != 0;
  return n;
}

namespace {

// What a worker needs between vfork and execv, made beforehand: the child runs in the driver's
// memory until it execs, so it may only make system calls, never allocate.
struct Exec {
  char* const* args;
  int log;
  const cpu_set_t* affinity;  // nullptr: not pinned
  const char* failed;         // the line to write if execv fails
  std::size_t failed_size;
  pid_t parent;  // > 0: the worker gets SIGTERM when this process dies (a pilot's workers)
};

[[noreturn]] void exec_worker(const Exec* e) {
  if (e->affinity) sched_setaffinity(0, sizeof *e->affinity, e->affinity);
  if (e->parent > 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != e->parent) ::_exit(75);  // it died before the line above
  }
  ::dup2(e->log, STDOUT_FILENO);
  ::dup2(e->log, STDERR_FILENO);
  const int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
  // The driver handles SIGINT itself and passes SIGTERM on; restore defaults for wetsim (a
  // vfork child has its own signal dispositions: the driver's stay).
  ::signal(SIGINT, SIG_DFL);
  ::signal(SIGTERM, SIG_DFL);
  ::execv(e->args[0], e->args);
  [[maybe_unused]] const ssize_t w = ::write(STDERR_FILENO, e->failed, e->failed_size);
  ::_exit(127);
}

}  // namespace

pid_t WorkerPool::start(const std::vector<std::string>& argv, const std::string& log_path,
                        int slots) {
  const bool fits = slots <= capacity();  // else every slot, unpinned (worker_pool.h)
  slots = std::clamp(slots, 1, capacity());
  std::vector<std::size_t> mine;
  for (std::size_t k = 0; k < slot_.size() && static_cast<int>(mine.size()) < slots; ++k) {
    if (slot_[k] == 0) mine.push_back(k);
  }
  if (static_cast<int>(mine.size()) < slots) throw std::logic_error("worker pool: no free slot");
  const bool pinned = fits && std::all_of(mine.begin(), mine.end(),
                                          [&](std::size_t k) { return cores_[k] >= 0; });
  const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) {
    throw std::runtime_error(
        fmt::format("{}: cannot open the worker log: {}", log_path, std::strerror(errno)));
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // vfork, not fork: fork copied the driver's page tables for every worker, a cost that grew
  // with the driver's memory (about half of perf's samples of a launch of 5,000 short runs,
  // in the kernel's copy_page_range and unmap_page_range).
  cpu_set_t set;
  CPU_ZERO(&set);
  for (std::size_t k : mine)
    if (cores_[k] >= 0) CPU_SET(cores_[k], &set);
  const std::string failed = fmt::format("wetsweep: cannot execute {}\n", argv[0]);
  const Exec plan{args.data(), log,           pinned ? &set : nullptr, failed.c_str(), failed.size(),
                  die_with_me_ ? ::getpid() : 0};
  const pid_t pid = ::vfork();
  if (pid == 0) exec_worker(&plan);
  if (pid < 0) {
    ::close(log);
    throw std::runtime_error(fmt::format("fork failed: {}", std::strerror(errno)));
  }
  ::close(log);
  for (std::size_t k : mine) slot_[k] = pid;
  return pid;
}

namespace {

// Each worker once, in slot order (a threaded worker holds several slots).
std::vector<pid_t> distinct_pids(const std::vector<pid_t>& slots) {
  std::vector<pid_t> out;
  for (pid_t p : slots) {
    if (p != 0 && std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  }
  return out;
}

}  // namespace

std::vector<WorkerExit> WorkerPool::reap() {
  std::vector<WorkerExit> out;
  for (const pid_t p : distinct_pids(slot_)) {
    int status = 0;
    const pid_t r = ::waitpid(p, &status, WNOHANG);
    WorkerExit e;
    e.pid = p;
    if (r < 0 && errno == ECHILD) {
      e.lost = true;
    } else if (r == p) {
      e.signaled = WIFSIGNALED(status);
      e.code = e.signaled ? WTERMSIG(status) : WEXITSTATUS(status);
    } else {
      continue;
    }
    out.push_back(e);
    std::replace(slot_.begin(), slot_.end(), p, pid_t{0});
  }
  return out;
}

void WorkerPool::signal_all(int sig) const {
  for (const pid_t p : distinct_pids(slot_)) ::kill(p, sig);
}

}  // namespace wetsweep
