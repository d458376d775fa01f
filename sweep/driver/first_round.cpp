#include "driver/first_round.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <tuple>
#include <map>

#include "plans/adaptive_plan.h"
#include "run_store.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;

// A folder of the process's own under the temporary directory, removed with it.
struct ScratchFolder {
  fs::path path = fs::temp_directory_path() / fmt::format("wetsweep-dry-run-{}", ::getpid());
  ScratchFolder() {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

}  // namespace

std::vector<FirstRoundTrial> first_round(const Study& study, const std::string& wetsim,
                                         int workers) {
  const ScratchFolder scratch;
  std::vector<FirstRoundTrial> out;
  {
    auto store = wetstore::Store::open((scratch.path / "dry_run.sqlite").string());
    const std::int64_t id = store->upsert_study(study.name, study.definition.dump());
    const auto plan = make_adaptive_plan({*store, id, study, wetsim, workers});
    if (!plan) return out;
    plan->advance();
    std::map<std::string, double> force;  // by run id, from the plan's trials
    for (const auto& c : store->chains(id))
      for (const auto& t : store->trials(id, c.chain)) force[t.run_id] = t.F_e;
    for (const auto& r : store->runs(id)) {
      const auto f = force.find(r.run_id);
      out.push_back({r.run_id, r.point_json, r.seed, f == force.end() ? 0.0 : f->second});
    }
  }
  std::sort(out.begin(), out.end(), [](const FirstRoundTrial& a, const FirstRoundTrial& b) {
    return std::tie(a.point_json, a.seed, a.F_e) < std::tie(b.point_json, b.seed, b.F_e);
  });
  return out;
}

}  // namespace wetsweep
