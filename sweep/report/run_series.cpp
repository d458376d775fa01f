#include "report/run_series.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <vector>

#include "contract/nearest_word.h"
#include "driver/command.h"
#include "driver/store_access.h"

namespace wetsweep {
namespace {

// The one run whose id starts with `prefix`; NotFound naming the ambiguity or the nearest id.
std::string run_id_of(const wetstore::Store& store, const std::string& prefix) {
  std::vector<std::string> ids, matches;
  for (const auto& r : store.runs(std::nullopt)) {
    ids.push_back(r.run_id);
    if (r.run_id.rfind(prefix, 0) == 0) matches.push_back(r.run_id);
  }
  if (matches.size() == 1) return matches.front();
  if (matches.empty()) {
    throw NotFound(fmt::format("{}: no run {}{}", store.path(), prefix,
                               wetcontract::did_you_mean(prefix, ids)));
  }
  throw NotFound(fmt::format("{}: {} runs start with {} ({}, ...): give more digits", store.path(),
                             matches.size(), prefix, matches.front()));
}

}  // namespace

int print_run_series(const std::string& db, const std::string& run, bool steps,
                     const std::string& wetsim, std::ostream& out) {
  const auto store = open_existing(db);
  const std::string id = run_id_of(*store, run);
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
