#include "report/forget.h"

#include <fmt/format.h>

#include <filesystem>
#include <system_error>

#include "common/store_access.h"
#include "driver/driver_lock.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;

std::uintmax_t folder_bytes(const fs::path& dir) {
  std::uintmax_t total = 0;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  }
  return total;
}

}  // namespace

int forget(const std::string& study, bool delete_runs, const DriverOptions& opt,
           std::ostream& out) {
  auto store = open_existing(opt.db);
  const DriverLock lock(opt.db);  // no driver may write the store meanwhile
  const std::int64_t id = study_or_throw(*store, study);
  const auto running = store->runs(id, wetstore::RunState::kRunning);
  if (!running.empty()) {
    throw StudyError(fmt::format(
        "study {}: {} run(s) still running (e.g. {}): stop them first (Ctrl-C its driver, or "
        "scancel the jobs and wetsweep sync)",
        study, running.size(), running.front().run_id));
  }
  const std::size_t linked = store->runs(id).size();
  const fs::path root = store->runs_folder();
  const std::vector<std::string> gone = store->forget_study(id);
  out << fmt::format("forgot study {}: {} of its {} runs removed from {} ({} shared with other "
                     "studies, or started from by their runs, kept)\n",
                     study, gone.size(), linked, store->path(), linked - gone.size());
  std::vector<fs::path> folders;
  std::uintmax_t bytes = 0;
  for (const std::string& run : gone) {
    if (!fs::exists(root / run)) continue;
    folders.push_back(root / run);
    bytes += folder_bytes(root / run);
  }
  if (!delete_runs) {
    out << fmt::format("their {} run folders ({:.1f} MB) stay in {} (--delete-runs removes "
                       "them)\n",
                       folders.size(), static_cast<double>(bytes) / 1e6, root.string());
    return 0;
  }
  out << fmt::format("deleting {} run folders ({:.1f} MB) in {}\n", folders.size(),
                     static_cast<double>(bytes) / 1e6, root.string());
  for (const fs::path& f : folders) fs::remove_all(f);  // throws naming the folder
  out << fmt::format("deleted {} run folders\n", folders.size());
  return 0;
}

}  // namespace wetsweep
