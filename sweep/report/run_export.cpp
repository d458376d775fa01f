#include "report/run_export.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "common/child_process.h"
#include "common/store_access.h"

namespace wetsweep {

int export_store_run(const std::string& db, const std::string& run,
                     const std::vector<std::string>& args, const std::string& wetsim) {
  const auto store = open_existing(db);
  const std::string id = run_id_or_throw(*store, run);
  std::vector<std::string> argv = {wetsim, "export",
                                   (std::filesystem::path(store->runs_folder()) / id).string()};
  argv.insert(argv.end(), args.begin(), args.end());
  const CommandOutput o = run_command(argv, 24 * 3600);  // a long run's every frame
  std::cout << o.out;
  std::cerr << o.err;
  if (o.status < 0) throw NotFound(o.failure(fmt::format("{} export", wetsim)));
  return o.status;
}

}  // namespace wetsweep
