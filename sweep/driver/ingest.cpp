#include "driver/ingest.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/result_row.h"
#include "contract/checkpoint_header.h"
#include "contract/exit_codes.h"
#include "contract/result_checksum.h"
#include "contract/result_document.h"
#include "contract/run_folder_files.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using wetstore::RunState;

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

std::string attempt_build(const fs::path& dir, double started_at) {
  const auto read = [](const fs::path& file) {
    std::ifstream in(file);
    return in ? json::parse(in, nullptr, false) : json();
  };
  const json r = read(dir / wetcontract::kResultFile);
  if (r.is_object() && r.contains("build") && r["build"].is_object()) return r["build"].dump();
  const json p = read(dir / wetcontract::kProgressFile);
  if (p.is_object() && p.contains("build") && p["build"].is_object() &&
      p.value("updated", 0.0) >= started_at - 1)  // the clocks of one host, to the second
    return p["build"].dump();
  return "";
}

// Takes a finished run folder's result.json into the store.
void ingest(wetstore::Store& store, const wetstore::RunRecord& run, const fs::path& dir) {
  const fs::path file = dir / wetcontract::kResultFile;
  json r;
  wetcontract::ResultDocument d;
  try {
    std::ifstream in(file);
    r = json::parse(in);
    if (const std::string why = wetcontract::result_checksum_problem(r); !why.empty())
      throw std::runtime_error(why);
    d = wetcontract::read_result(r, file.string());
  } catch (const std::exception& e) {
    store.mark_state(run.run_id, RunState::kFailed,
                     fmt::format("{}: result.json unreadable: {}", file.string(), e.what()), 0,
                     run.last_checkpoint_step, run.wall_seconds, now_unix());
    return;
  }
  if (d.status == wetcontract::kStatusFailed) {  // steps_taken is where it failed
    store.mark_state(run.run_id, RunState::kFailed, d.error.value_or("failed"),
                     d.exit_code.value_or(wetcontract::kExitUnstable), checkpoint_step(dir),
                     d.performance.wall_seconds, now_unix());
    return;
  }
  wetstore::RunResult row = result_row(run.run_id, d, r);
  row.files_stamp = result_stamp(row, dir);
  store.store_result(row, static_cast<std::int64_t>(d.steps_taken),
                     d.performance.wall_seconds, now_unix());
}

}  // namespace wetsweep
