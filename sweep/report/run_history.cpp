#include "report/run_history.h"

#include <fmt/format.h>

#include <ctime>
#include <filesystem>

#include "common/run_label.h"
#include "common/store_access.h"
#include "report/build_provenance.h"

namespace wetsweep {
namespace {

std::string utc(double unix_seconds) {
  if (!(unix_seconds > 0)) return "-";
  const auto t = static_cast<std::time_t>(unix_seconds);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S", std::gmtime(&t));
  return buf;
}

}  // namespace

nlohmann::json attempts_json(const std::vector<wetstore::Attempt>& attempts) {
  nlohmann::json all = nlohmann::json::array();
  for (const wetstore::Attempt& a : attempts) {
    all.push_back({{"attempt", a.attempt},
                   {"backend", a.backend},
                   {"host", a.host},
                   {"pid", a.pid ? nlohmann::json(a.pid) : nlohmann::json()},
                   {"job", a.job.empty() ? nlohmann::json() : nlohmann::json(a.job)},
                   {"started_at", a.started_at},
                   {"ended_at", a.ended_at > 0 ? nlohmann::json(a.ended_at) : nlohmann::json()},
                   {"end_state", a.end_state.empty() ? nlohmann::json() : nlohmann::json(a.end_state)},
                   {"exit_code", a.exit_code},
                   {"reason", a.reason},
                   {"step", a.step},
                   {"build", a.build.empty() ? nlohmann::json()
                                             : nlohmann::json::parse(a.build, nullptr, false)}});
  }
  return all;
}

int print_history(const std::string& db, const std::string& run, bool as_json, std::ostream& out) {
  const auto store = open_existing(db);
  const std::string id = run_id_or_throw(*store, run);
  const auto record = *store->run(id);
  const auto attempts = store->attempts(id);
  if (as_json) {
    out << nlohmann::json{{"run_id", id},
                          {"folder", (std::filesystem::path(store->runs_folder()) / id).string()},
                          {"attempts", record.attempts},
                          {"history", attempts_json(attempts)}}
               .dump(2)
        << "\n";
    return 0;
  }
  out << fmt::format("{}: {}, {} attempt(s)\n", run_label(record), wetstore::to_string(record.state),
                     record.attempts);
  if (static_cast<int>(attempts.size()) < record.attempts) {
    out << fmt::format("  the first {} attempt(s) ran before the store kept a history (schema 9)\n",
                       record.attempts - static_cast<int>(attempts.size()));
  }
  for (const wetstore::Attempt& a : attempts) {
    out << fmt::format("  #{} {} on {}{}: {} .. {}, {}{}, step {}{}\n", a.attempt, a.backend,
                       a.host.empty() ? "?" : a.host,
                       !a.job.empty() ? " job " + a.job : a.pid ? fmt::format(" pid {}", a.pid) : "",
                       utc(a.started_at), utc(a.ended_at),
                       a.end_state.empty() ? "running" : a.end_state,
                       a.end_state.empty() ? "" : fmt::format(" (exit {})", a.exit_code), a.step,
                       a.reason.empty() ? "" : ": " + a.reason.substr(0, 300));
    // What made it, as its worker reported it (schema 12; older builds reported nothing).
    out << "     made by: "
        << (a.build.empty() ? std::string("not reported (a worker of an older build, or one that "
                                          "died before it reported)")
                            : wetcontract::describe_build(parse_build(a.build)))
        << "\n";
  }
  return 0;
}

}  // namespace wetsweep
