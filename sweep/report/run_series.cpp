#include "report/run_series.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <vector>

#include "common/child_process.h"
#include "common/store_access.h"

namespace wetsweep {
int print_run_series(const std::string& db, const std::string& run, bool steps,
                     const std::string& wetsim, std::ostream& out) {
  const auto store = open_existing(db);
  const std::string id = run_id_or_throw(*store, run);
  std::vector<std::string> argv = {wetsim, "series",
                                   (std::filesystem::path(store->runs_folder()) / id).string()};
  if (steps) argv.push_back("--steps");
  const CommandOutput o = run_command(argv, 3600);
  out << o.out;
  std::cerr << o.err;
  if (o.status < 0) throw NotFound(o.failure(fmt::format("{} series", wetsim)));
  return o.status;
}

}  // namespace wetsweep
