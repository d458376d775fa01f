#include "driver/orphans.h"

#include <fmt/format.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <thread>

#include "contract/run_folder_files.h"
#include "driver/ingest.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using wetstore::RunState;

// Alive, not a zombie, and a wetsim working in `dir` (pids are reused).
bool is_our_worker(std::int64_t pid, const fs::path& dir) {
  if (pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) != 0) return false;
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string s;
  std::getline(stat, s);
  const auto close = s.rfind(')');
  if (close == std::string::npos || close + 2 >= s.size() || s[close + 2] == 'Z') return false;
  std::ifstream cmd(fmt::format("/proc/{}/cmdline", pid));
  std::string c((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
  for (char& ch : c) ch = ch == '\0' ? ' ' : ch;
  return c.find("wetsim") != std::string::npos && c.find(dir.string()) != std::string::npos;
}

}  // namespace

void stop_orphans(wetstore::Store& store, const std::string& host, const fs::path& root,
                  const std::map<std::string, wetstore::RunRecord>& watched) {
  for (const wetstore::RunRecord& r : store.runs(std::nullopt, RunState::kRunning)) {
    if (watched.contains(r.run_id)) continue;
    const fs::path dir = root / r.run_id;
    if (r.host != host) {
      std::cerr << fmt::format(
          "wetsweep: run {} was running on host {}; this local driver "
          "takes it over from its checkpoint\n",
          r.run_id, r.host);
    } else if (is_our_worker(r.pid, dir)) {
      std::cerr << fmt::format(
          "wetsweep: run {}: its worker (pid {}) outlived its driver; "
          "asking it to checkpoint and stop\n",
          r.run_id, r.pid);
      ::kill(static_cast<pid_t>(r.pid), SIGTERM);
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
      while (is_our_worker(r.pid, dir) && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      if (is_our_worker(r.pid, dir)) ::kill(static_cast<pid_t>(r.pid), SIGKILL);
    }
    if (fs::exists(dir / wetcontract::kResultFile)) {
      ingest(store, r, dir);
    } else {
      store.mark_state(r.run_id, RunState::kInterrupted, "its driver stopped without it", 0,
                       r.last_checkpoint_step, r.wall_seconds, now_unix());
    }
  }
}

}  // namespace wetsweep
