#include "driver/ingest.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "contract/checkpoint_header.h"
#include "contract/result_checksum.h"
#include "contract/run_folder_files.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetstore::RunState;

std::optional<wetstore::CriticalValue> critical(const json& r, const char* name) {
  if (!r.contains("critical") || !r["critical"].contains(name)) return std::nullopt;
  const json& c = r["critical"][name];
  return wetstore::CriticalValue{c["estimate"], c["low"], c["high"]};
}

}  // namespace

double now_unix() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

bool has_checkpoint(const fs::path& dir) {
  for (const char* f : wetcontract::kCheckpointFiles) {
    if (fs::exists(dir / f)) return true;
  }
  return false;
}

// From the headers alone (wetsim verifies the whole file when it resumes from one).
std::int64_t checkpoint_step(const fs::path& dir) {
  std::int64_t best = 0;
  for (const char* f : wetcontract::kCheckpointFiles) {
    std::ifstream in(dir / f, std::ios::binary);
    std::array<unsigned char, wetcontract::kCheckpointHeaderBytes> head{};
    if (!in.read(reinterpret_cast<char*>(head.data()), head.size())) continue;
    const auto h = wetcontract::decode_checkpoint_header(head.data(), head.size());
    if (!h) continue;
    best = std::max(best, static_cast<std::int64_t>(h->step));
  }
  return best;
}

std::string log_tail(const fs::path& log, std::size_t max_chars) {
  std::ifstream in(log);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text.size() > max_chars ? "..." + text.substr(text.size() - max_chars) : text;
}

wetstore::RunResult result_row(const std::string& run_id, const json& r) {
  wetstore::RunResult res;
  res.run_id = run_id;
  res.status = r.value("status", std::string("done"));
  res.F_s = critical(r, "F_s");
  res.F_f = critical(r, "F_f");
  res.particle_steps_per_second =
      r.value("performance", json::object()).value("particle_steps_per_second", 0.0);
  res.result_json = r.dump();
  return res;
}

// Takes a finished run folder's result.json into the store.
void ingest(wetstore::Store& store, const wetstore::RunRecord& run, const fs::path& dir) {
  json r;
  try {
    std::ifstream in(dir / wetcontract::kResultFile);
    r = json::parse(in);
    if (const std::string why = wetcontract::result_checksum_problem(r); !why.empty())
      throw std::runtime_error(why);
  } catch (const std::exception& e) {
    store.mark_state(run.run_id, RunState::kFailed,
                     fmt::format("{}: result.json unreadable: {}",
                                 (dir / wetcontract::kResultFile).string(), e.what()),
                     0, run.last_checkpoint_step, run.wall_seconds, now_unix());
    return;
  }
  const double wall = r.value("performance", json::object()).value("wall_seconds", 0.0);
  const std::int64_t steps = r.value("steps_taken", std::int64_t{0});
  if (r.value("status", std::string()) == "failed") {  // steps_taken is where it failed
    store.mark_state(run.run_id, RunState::kFailed, r.value("error", std::string("failed")),
                     r.value("exit_code", 3), checkpoint_step(dir), wall, now_unix());
    return;
  }
  store.store_result(result_row(run.run_id, r), steps, wall, now_unix());
}

}  // namespace wetsweep
