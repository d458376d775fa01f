#include "archive/leftovers.h"

#include <fcntl.h>
#include <signal.h>

#include <unistd.h>

#include <cerrno>

namespace wetsweep {

void remove_dead_leftovers(const std::filesystem::path& dir, const std::vector<std::string>& prefixes) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    for (const std::string& prefix : prefixes) {
      if (n.size() <= prefix.size() || n.rfind(prefix, 0) != 0) continue;
      const std::string pid = n.substr(prefix.size());
      if (pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
      if (::kill(static_cast<pid_t>(std::stol(pid)), 0) == 0 || errno == EPERM) continue;  // alive
      std::error_code gone;
      std::filesystem::remove_all(e.path(), gone);
    }
  }
}

std::filesystem::path store_scratch(const std::filesystem::path& db, const std::string& what) {
  const std::filesystem::path store = std::filesystem::absolute(db);
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on the chain of operator+.
  std::string prefix = ".";
  prefix.append(store.filename().string()).append(".").append(what).append(".");
  remove_dead_leftovers(store.parent_path(), {prefix});
  return store.parent_path() / (prefix + std::to_string(::getpid()));
}

void sync_folder(const std::filesystem::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace wetsweep
