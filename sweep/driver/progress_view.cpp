#include "driver/progress_view.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/run_label.h"
#include "contract/progress_document.h"
#include "contract/run_folder_files.h"
#include "driver/ingest.h"

namespace wetsweep {

namespace fs = std::filesystem;

std::optional<RunProgress> read_progress(const fs::path& dir) {
  std::ifstream in(dir / wetcontract::kProgressFile);
  if (!in) return std::nullopt;
  try {
    const auto d = wetcontract::read_document<wetcontract::ProgressDocument>(
        nlohmann::json::parse(in), wetcontract::kProgressFile);
    RunProgress p;
    p.forcing_time = d.forcing_time;
    p.particle_steps_per_second = d.particle_steps_per_second;
    p.eta_seconds_at_most = d.eta_seconds_at_most;
    p.fraction = d.planned_steps > 0
                     ? std::min(1.0, static_cast<double>(d.step) / static_cast<double>(d.planned_steps))
                     : 0.0;
    p.age_seconds = now_unix() - d.updated;
    p.step = static_cast<std::int64_t>(d.step);
    p.forcing = d.phase >= 3;  // forcing, done (sim/state/state.h: Phase)
    p.F_e = d.F_e;
    p.forcing_step = d.forcing_step;
    p.forcing_steps = d.forcing_steps;
    return p;
  } catch (const std::exception&) {
    return std::nullopt;  // being replaced right now: next time
  }
}

std::string progress_label(const RunProgress& p) {
  if (!p.forcing) return "preparing";
  return fmt::format("F_e = {:.6g}, forcing step {}/{}, t = {:.0f} tau", p.F_e,
                     std::min(p.forcing_step + 1, p.forcing_steps), p.forcing_steps,
                     p.forcing_time);
}

std::string format_duration(double s) {
  if (s < 0) return "?";
  if (s < 120) return fmt::format("{:.0f}s", s);
  if (s < 7200) return fmt::format("{:.0f}m", s / 60);
  return fmt::format("{:.1f}h", s / 3600);
}

double work_share(const std::map<wetstore::RunState, double>& cost_by_state,
                  const std::map<wetstore::RunState, int>& count_by_state,
                  const std::vector<RunningShare>& running) {
  using wetstore::RunState;
  const auto finished = [](const auto& by_state) {
    double sum = 0, all = 0;
    for (const auto& [state, v] : by_state) {
      all += v;
      if (state == RunState::kDone || state == RunState::kFailed) sum += v;
    }
    return std::pair{sum, all};
  };
  auto [done_cost, all_cost] = finished(cost_by_state);
  if (all_cost > 0) {
    for (const RunningShare& r : running) done_cost += r.cost * std::clamp(r.fraction, 0.0, 1.0);
    return std::min(1.0, done_cost / all_cost);
  }
  auto [done_runs, all_runs] = finished(count_by_state);
  for (const RunningShare& r : running) done_runs += std::clamp(r.fraction, 0.0, 1.0);
  return all_runs > 0 ? std::min(1.0, done_runs / all_runs) : 0.0;
}

std::string ProgressView::summary(const wetstore::Store& store,
                                  const std::map<std::string, wetstore::RunRecord>& running,
                                  const fs::path& root) const {
  std::map<wetstore::RunState, int> c;
  std::map<wetstore::RunState, double> cost;
  for (const auto id : studies_) {
    for (const auto& [state, n] : store.counts(id)) c[state] += n;
    for (const auto& [state, v] : store.costs(id)) cost[state] += v;
  }
  const int waiting = c[wetstore::RunState::kPending] + c[wetstore::RunState::kInterrupted];
  const int total = c[wetstore::RunState::kDone] + c[wetstore::RunState::kFailed] + waiting +
                    static_cast<int>(running.size());
  std::vector<RunningShare> shares;
  std::string runs;
  for (const auto& [id, r] : running) {
    const auto p = read_progress(root / r.run_id);
    if (!p) {
      runs += fmt::format(" | {}: starting", run_label(r));
      continue;
    }
    shares.push_back({r.cost, p->fraction});
    runs += fmt::format(" | {}: {}, ETA<{}", run_label(r), progress_label(*p),
                        format_duration(p->eta_seconds_at_most));
  }
  // The study-wide share of the work (above) and, once this session has moved it, the time
  // left at this session's pace. An adaptive study registers later rounds as it goes, so its
  // share counts the runs registered so far.
  const double share = work_share(cost, c, shares);
  const auto now = std::chrono::steady_clock::now();
  if (first_share_ < 0) first_share_ = share, first_at_ = now;
  const double moved = share - first_share_;
  const double elapsed = std::chrono::duration<double>(now - first_at_).count();
  const std::string eta =
      moved > 0 && elapsed > 0 ? format_duration((1 - share) * elapsed / moved) : "?";
  return fmt::format("{:.0f} % of the work of {} runs, ETA ~{} | done {}, running {}, waiting {}, "
                     "failed {}{}",
                     100 * share, total, eta, c[wetstore::RunState::kDone], running.size(),
                     waiting, c[wetstore::RunState::kFailed], runs);
}

void ProgressView::log(const std::string& line) {
  if (live_ && !line_.empty()) out_ << "\r\033[K";
  out_ << line << "\n";
  if (live_ && !line_.empty()) out_ << line_;
  out_.flush();
}

void ProgressView::update(const wetstore::Store& store,
                          const std::map<std::string, wetstore::RunRecord>& running,
                          const fs::path& root) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (live_ ? 1.0 : 30.0)) return;
  last_ = now;
  const std::string s = summary(store, running, root);
  if (live_) {
    line_ = s.size() > 160 ? s.substr(0, 157) + "..." : s;
    out_ << "\r\033[K" << line_;
    out_.flush();
  } else {
    out_ << "wetsweep: " << s << "\n";
  }
}

void ProgressView::done() {
  if (live_ && !line_.empty()) out_ << "\r\033[K";
  line_.clear();
  out_.flush();
}

}  // namespace wetsweep
