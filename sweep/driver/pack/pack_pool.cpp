#include "driver/pack/pack_pool.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "driver/executor.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kReady = "ready";
constexpr const char* kClaimed = "claimed";
constexpr const char* kEnded = "ended";
constexpr const char* kPilots = "pilots";
constexpr const char* kClosed = "closed";

std::optional<json> read_json(const fs::path& path) {
  std::ifstream f(path);
  if (!f) return std::nullopt;
  std::stringstream s;
  s << f.rdbuf();
  json j = json::parse(s.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

// "SEQ-RUN.json" -> RUN; "" if the name is not one of ours.
std::string run_of(const std::string& name) {
  const auto dash = name.find('-');
  if (dash == std::string::npos || name.size() < 6 || name.substr(name.size() - 5) != ".json") {
    return "";
  }
  return name.substr(dash + 1, name.size() - 5 - dash - 1);
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (!n.empty() && n[0] != '.') out.push_back(n);  // not a temporary file
  }
  std::sort(out.begin(), out.end());
  return out;
}

json task_json(const PoolTask& t) {
  return {{"run_id", t.worker.run_id},     {"dir", t.worker.dir},
          {"fresh_argv", t.worker.fresh_argv}, {"resume_argv", t.worker.resume_argv},
          {"slots", t.worker.slots},       {"expected_seconds", t.expected_seconds}};
}

std::optional<PoolTask> task_of(const json& j, const std::string& file) {
  try {
    PoolTask t;
    t.worker.run_id = j.at("run_id").get<std::string>();
    t.worker.dir = j.at("dir").get<std::string>();
    t.worker.fresh_argv = j.at("fresh_argv").get<std::vector<std::string>>();
    t.worker.resume_argv = j.at("resume_argv").get<std::vector<std::string>>();
    t.worker.slots = std::max(1, j.at("slots").get<int>());
    t.expected_seconds = j.value("expected_seconds", -1.0);
    t.file = file;
    if (t.worker.fresh_argv.empty() || t.worker.resume_argv.empty()) return std::nullopt;
    return t;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

PackPool::PackPool(fs::path folder) : folder_(std::move(folder)) {
  for (const char* sub : {kReady, kClaimed, kEnded, kPilots}) fs::create_directories(folder_ / sub);
}

void PackPool::offer(const PoolTask& task, long long seq) {
  std::error_code ec;
  fs::remove(folder_ / kClosed, ec);  // work again: the pilots wait for it
  withdraw(task.worker.run_id);  // one offer per run: an older one (a retry) goes
  write_backend_file(folder_ / kReady / fmt::format("{:020d}-{}.json", seq, task.worker.run_id),
              task_json(task).dump());
}

std::vector<std::string> PackPool::ready_runs() const {
  std::vector<std::string> out;
  for (const std::string& n : names_in(folder_ / kReady)) {
    if (const std::string r = run_of(n); !r.empty()) out.push_back(r);
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> PackPool::claims() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& pilot : names_in(folder_ / kClaimed)) {
    for (const std::string& n : names_in(folder_ / kClaimed / pilot)) {
      if (const std::string r = run_of(n); !r.empty()) out.emplace_back(pilot, r);
    }
  }
  return out;
}

std::vector<PoolEnd> PackPool::ends() const {
  std::vector<PoolEnd> out;
  for (const std::string& n : names_in(folder_ / kEnded)) {
    const auto j = read_json(folder_ / kEnded / n);
    if (!j) continue;  // being written (it is renamed into place whole): the next look
    PoolEnd e;
    e.run_id = j->value("run_id", "");
    e.pilot = j->value("pilot", "");
    e.job = j->value("job", "");
    e.host = j->value("host", "");
    e.signaled = j->value("signaled", false);
    e.code = j->value("code", 0);
    e.started_at = j->value("started_at", 0.0);
    e.ended_at = j->value("ended_at", 0.0);
    if (!e.run_id.empty() && n == e.run_id + ".json") out.push_back(e);
  }
  return out;
}

void PackPool::drop_end(const std::string& run_id) {
  std::error_code ec;
  fs::remove(folder_ / kEnded / (run_id + ".json"), ec);
}

void PackPool::drop_claim(const std::string& pilot, const std::string& run_id) {
  std::error_code ec;
  for (const std::string& n : names_in(folder_ / kClaimed / pilot)) {
    if (run_of(n) == run_id) fs::remove(folder_ / kClaimed / pilot / n, ec);
  }
}

void PackPool::withdraw(const std::string& run_id) {
  std::error_code ec;
  for (const std::string& n : names_in(folder_ / kReady)) {
    if (run_of(n) == run_id) fs::remove(folder_ / kReady / n, ec);
  }
}

std::vector<PilotRecord> PackPool::pilots() const {
  std::vector<PilotRecord> out;
  for (const std::string& n : names_in(folder_ / kPilots)) {
    const auto j = read_json(folder_ / kPilots / n);
    if (!j) continue;
    PilotRecord p;
    p.pilot = j->value("pilot", "");
    p.job = j->value("job", "");
    p.host = j->value("host", "");
    p.cpus = j->value("cpus", 0);
    p.started_at = j->value("started_at", 0.0);
    p.updated_at = j->value("updated_at", 0.0);
    if (j->contains("ended_at") && (*j)["ended_at"].is_number()) p.ended_at = (*j)["ended_at"];
    p.busy_core_seconds = j->value("busy_core_seconds", 0.0);
    p.runs_started = j->value("runs_started", 0);
    p.runs_ended = j->value("runs_ended", 0);
    p.why_ended = j->value("why_ended", "");
    out.push_back(p);
  }
  return out;
}

void PackPool::close() { write_backend_file(folder_ / kClosed, ""); }

bool PackPool::closed() const { return fs::exists(folder_ / kClosed); }

std::vector<std::string> PackPool::ready_files() const { return names_in(folder_ / kReady); }

std::optional<PoolTask> PackPool::read_ready(const std::string& file) const {
  const auto j = read_json(folder_ / kReady / file);
  if (!j) return std::nullopt;
  return task_of(*j, file);
}

bool PackPool::claim(const PoolTask& task, const std::string& pilot) {
  const fs::path mine = folder_ / kClaimed / pilot;
  fs::create_directories(mine);
  std::error_code ec;
  fs::rename(folder_ / kReady / task.file, mine / task.file, ec);
  return !ec;  // gone: another pilot took it, or the driver withdrew it
}

void PackPool::unclaim(const PoolTask& task, const std::string& pilot) {
  std::error_code ec;
  fs::rename(folder_ / kClaimed / pilot / task.file, folder_ / kReady / task.file, ec);
}

void PackPool::record_end(const PoolEnd& e, const std::string& claimed_file) {
  write_backend_file(folder_ / kEnded / (e.run_id + ".json"),
              json{{"run_id", e.run_id},
                   {"pilot", e.pilot},
                   {"job", e.job},
                   {"host", e.host},
                   {"signaled", e.signaled},
                   {"code", e.code},
                   {"started_at", e.started_at},
                   {"ended_at", e.ended_at}}
                  .dump());
  std::error_code ec;
  fs::remove(folder_ / kClaimed / e.pilot / claimed_file, ec);
}

void PackPool::record_pilot(const PilotRecord& p) {
  json j = {{"pilot", p.pilot},
            {"job", p.job},
            {"host", p.host},
            {"cpus", p.cpus},
            {"started_at", p.started_at},
            {"updated_at", p.updated_at},
            {"ended_at", p.ended_at ? json(*p.ended_at) : json(nullptr)},
            {"busy_core_seconds", p.busy_core_seconds},
            {"runs_started", p.runs_started},
            {"runs_ended", p.runs_ended},
            {"why_ended", p.why_ended}};
  write_backend_file(folder_ / kPilots / (p.pilot + ".json"), j.dump(2));
}

PilotChoice choose_for_time_left(double expected_seconds, double seconds_to_warning,
                                 bool start_late) {
  if (expected_seconds < 0 || expected_seconds <= seconds_to_warning) return PilotChoice::kStart;
  return start_late ? PilotChoice::kStartLate : PilotChoice::kLeave;
}

std::optional<PackingEfficiency> packing_efficiency(const std::vector<PilotRecord>& pilots) {
  if (pilots.empty()) return std::nullopt;
  PackingEfficiency e;
  for (const PilotRecord& p : pilots) {
    e.allocations += 1;
    e.busy_core_seconds += p.busy_core_seconds;
    const double end = p.ended_at.value_or(p.updated_at);
    e.held_core_seconds += p.cpus * std::max(0.0, end - p.started_at);
  }
  return e;
}

}  // namespace wetsweep
