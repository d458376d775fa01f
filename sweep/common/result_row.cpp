#include "common/result_row.h"

#include <fmt/format.h>

#include "contract/fnv_hash.h"
#include "contract/run_folder_files.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::optional<wetstore::CriticalValue> critical(const std::optional<wetcontract::CriticalForce>& c) {
  if (!c) return std::nullopt;
  return wetstore::CriticalValue{c->estimate, c->low, c->high};
}

}  // namespace

std::string folder_stamp(const fs::path& dir) {
  std::string s;
  for (const char* name : {wetcontract::kSpecFile, wetcontract::kRunFile, wetcontract::kResultFile}) {
    std::error_code ec;
    const auto size = fs::file_size(dir / name, ec);
    const auto time = ec ? fs::file_time_type() : fs::last_write_time(dir / name, ec);
    s += ec ? fmt::format("{} -;", name)
            : fmt::format("{} {} {};", name, size, time.time_since_epoch().count());
  }
  return s;
}

std::string result_stamp(const wetstore::RunResult& row, const fs::path& dir) {
  const auto critical = [](const std::optional<wetstore::CriticalValue>& c) {
    return c ? fmt::format("{} {} {}", c->estimate, c->low, c->high) : std::string("-");
  };
  const std::string text = fmt::format("{}\n{}\n{}\n{}", row.outcome, critical(row.F_s),
                                       critical(row.F_f), row.result_json);
  return fmt::format("{}row {:016x}", folder_stamp(dir), wetcontract::fnv1a(text));
}

wetstore::RunResult result_row(const std::string& run_id, const wetcontract::ResultDocument& d,
                               const json& file) {
  wetstore::RunResult res;
  res.run_id = run_id;
  res.outcome = d.outcome.value_or(wetcontract::kOutcomeUndetermined);
  res.F_s = critical(d.critical.F_s);
  res.F_f = critical(d.critical.F_f);
  res.particle_steps_per_second = d.performance.particle_steps_per_second;
  res.result_json = file.dump();
  return res;
}

}  // namespace wetsweep
