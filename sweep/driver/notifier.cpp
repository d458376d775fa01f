#include "driver/notifier.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "common/child_process.h"

namespace wetsweep {

using wetstore::RunState;

Notifier::Notifier(const wetstore::Store& store, const DriverOptions& opt,
                   const std::vector<std::int64_t>& studies)
    : store_(store), stall_seconds_(opt.notify_stall_minutes * 60) {
  for (const std::string& name : store.study_names()) {
    const std::int64_t id = *store.study_id(name);
    if (std::find(studies.begin(), studies.end(), id) == studies.end()) continue;
    std::string command = opt.notify;
    if (command.empty()) {  // the study's own "notify" key
      const auto def = nlohmann::json::parse(store.study_definition(name), nullptr, false);
      if (def.is_object() && def.contains("notify") && def["notify"].is_string())
        command = def["notify"].get<std::string>();
    }
    if (command.empty()) continue;
    Watched w{name, command, {}, false, false};
    for (const auto& r : store.runs(id, RunState::kFailed)) w.failed.insert(r.run_id);
    const auto c = store.counts(id);
    w.had_work = c.at(RunState::kPending) + c.at(RunState::kRunning) + c.at(RunState::kInterrupted) > 0;
    studies_[id] = std::move(w);
  }
}

void Notifier::after_ends(ProgressView& view) {
  last_end_ = std::chrono::steady_clock::now();
  stall_told_ = false;
  for (auto& [id, w] : studies_) {
    for (const auto& r : store_.runs(id, RunState::kFailed)) {
      if (!w.failed.insert(r.run_id).second) continue;
      send(w, id, "run_failed", r.run_id, r.error.substr(0, 500), view);
    }
    const auto c = store_.counts(id);
    const int open = c.at(RunState::kPending) + c.at(RunState::kRunning) + c.at(RunState::kInterrupted);
    if (open > 0) {
      w.had_work = true;
      w.finished = false;
    } else if (w.had_work && !w.finished) {
      w.finished = true;
      send(w, id, "finished", "",
           fmt::format("{} done, {} failed", c.at(RunState::kDone), c.at(RunState::kFailed)), view);
    }
  }
}

void Notifier::idle(std::size_t running, ProgressView& view) {
  if (studies_.empty() || running == 0 || stall_told_ || !(stall_seconds_ > 0)) return;
  const double quiet =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - last_end_).count();
  if (quiet < stall_seconds_) return;
  stall_told_ = true;  // once per quiet spell
  for (const auto& [id, w] : studies_) {
    send(w, id, "stalled", "",
         fmt::format("no run ended for {:.0f} s while {} run", quiet, running), view);
  }
}

void Notifier::send(const Watched& w, std::int64_t id, const std::string& event,
                    const std::string& run, const std::string& message, ProgressView& view) const {
  const auto c = store_.counts(id);
  std::vector<std::string> argv = {
      "env",
      "WETSWEEP_EVENT=" + event,
      "WETSWEEP_STUDY=" + w.name,
      "WETSWEEP_STORE=" + store_.path(),
      "WETSWEEP_RUN=" + run,
      "WETSWEEP_MESSAGE=" + message,
      fmt::format("WETSWEEP_DONE={}", c.at(RunState::kDone)),
      fmt::format("WETSWEEP_FAILED={}", c.at(RunState::kFailed)),
      fmt::format("WETSWEEP_RUNNING={}", c.at(RunState::kRunning)),
      fmt::format("WETSWEEP_WAITING={}", c.at(RunState::kPending) + c.at(RunState::kInterrupted)),
      "/bin/sh", "-c", w.command};
  const CommandOutput o = run_command(argv, 60);
  if (!o.ok()) {
    view.log(fmt::format("wetsweep: the notify command for {} of study {} did not succeed ({}); "
                         "going on",
                         event, w.name, o.failure("notify")));
  }
}

}  // namespace wetsweep
