#include "report/reports.h"

#include <fmt/format.h>
#include <sys/stat.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/run_label.h"
#include "contract/run_folder_files.h"
#include "common/store_access.h"
#include "driver/backoff.h"
#include "driver/executor.h"
#include "driver/ingest.h"
#include "driver/pack/pack_pool.h"
#include "driver/progress_view.h"
#include "driver/slurm/slurm_queue.h"
#include "estimate/threshold_fit.h"
#include "report/eq15.h"
#include "report/results_view.h"
#include "report/study_eta.h"
#include "report/threshold_report.h"
#include "run_store.h"

namespace wetsweep {
namespace {

// The store learns a checkpoint's step only when an attempt ends (workers never write it), so
// for a running run it holds the previous attempt's: the run folder says what is newer, by the
// age of its newest checkpoint file.
std::string running_checkpoint(const std::filesystem::path& dir) {
  struct stat st {};
  if (::stat((dir / wetcontract::kCheckpointFile).c_str(), &st) != 0) return ", no checkpoint yet";
  return fmt::format(", checkpointed {} ago",
                     format_duration(std::max(0.0, now_unix() - static_cast<double>(st.st_mtime))));
}

namespace fs = std::filesystem;
using nlohmann::json;
using wetstore::RunState;

}  // namespace

json state_point_json(const wetstore::PointSummary& p) {
  const wetstore::StatePoint& sp = p.state_point;
  const double eq = eq15_Fs(sp.phi, sp.epsilon, sp.L);
  json j = {{"point", json::parse(p.point_json)},
            {"phi", sp.phi},
            {"epsilon", sp.epsilon},
            {"L", sp.L},
            {"n_Fs", p.n_Fs},
            {"n_Ff", p.n_Ff},
            {"Fs_eq15", std::isfinite(eq) ? json(eq) : json(nullptr)}};
  // A standard error of 0 (one run, or runs that all gave the same value) resolves nothing:
  // null, and the threshold model's interval says what the data resolve.
  const auto se = [](int n, double v) { return n > 1 && v > 0 ? json(v) : json(nullptr); };
  // The mean's 95 % interval over the runs: mean -+ t_{n-1} se (Student: two or three ramps
  // give t = 12.7 or 4.3, not 1.96); none where the se resolves nothing.
  const auto interval = [&](const char* low, const char* high, int n, double mean, double v) {
    if (!(n > 1 && v > 0)) return;
    const double t = student_t975(n - 1);
    j[low] = mean - t * v;
    j[high] = mean + t * v;
  };
  if (p.n_Fs > 0) {
    j["Fs_mean"] = p.Fs_mean;
    j["Fs_se"] = se(p.n_Fs, p.Fs_se);
    j["Fs_L_over_8eps"] = p.Fs_mean * sp.L / (8.0 * sp.epsilon);
    interval("Fs_mean_low", "Fs_mean_high", p.n_Fs, p.Fs_mean, p.Fs_se);
  }
  if (p.n_Ff > 0) {
    j["Ff_mean"] = p.Ff_mean;
    j["Ff_se"] = se(p.n_Ff, p.Ff_se);
    interval("Ff_low", "Ff_high", p.n_Ff, p.Ff_mean, p.Ff_se);
  }
  if (j.contains("Fs_mean_low") || j.contains("Ff_low"))
    j["mean_interval"] = "95 %: mean -+ t_{n-1} standard errors over the point's runs";
  return j;
}

int print_status(const std::string& db, const std::optional<std::string>& study,
                 const StatusOptions& opt, std::ostream& out) {
  const int workers = opt.workers;
  auto store = open_existing(db);
  const fs::path root = store->runs_folder();
  // Why runs wait that no study says: the batch system refused, or its limits hold runs back.
  out << describe_waits(*store, now_unix());
  if (fs::exists(root / "slurm" / "pool")) {  // packed allocations: how full they were
    if (const auto e = packing_efficiency(PackPool(root / "slurm" / "pool").pilots())) {
      out << fmt::format(
          "packed allocations: {} pilot(s), {:.1f} core-hours held, {:.1f} used by runs "
          "(packing efficiency {:.1f} %)\n",
          e->allocations, e->held_core_seconds / 3600, e->busy_core_seconds / 3600,
          100 * e->fraction());
    }
  }
  // What the cluster says of the runs in Slurm jobs, asked once: a job that has left the
  // queue ended, and the next sync books how.
  std::optional<std::map<std::string, QueuedTask>> queue;
  std::string queue_error;
  for (const auto& r : store->runs(std::nullopt, RunState::kRunning)) {
    if (r.job.empty() || queue || !queue_error.empty()) continue;
    try {
      queue = SlurmCluster().queued();
    } catch (const ExecutorError& e) {
      queue_error = e.what();
    }
  }
  for (const std::string& name : studies_or_throw(*store, study)) {
    const std::int64_t id = *store->study_id(name);
    const auto c = store->counts(id);
    const std::string backend = store->study_backend(id).first;
    // A study that never ran says so: registered runs all pending are not "nothing left".
    const bool unstarted = c.at(RunState::kRunning) + c.at(RunState::kInterrupted) +
                               c.at(RunState::kDone) + c.at(RunState::kFailed) ==
                           0;
    out << fmt::format("study {}: pending {}, running {}, interrupted {}, done {}, failed {}{}{}\n",
                       name, c.at(RunState::kPending), c.at(RunState::kRunning),
                       c.at(RunState::kInterrupted), c.at(RunState::kDone), c.at(RunState::kFailed),
                       backend == "local" ? "" : " (on " + backend + ")",
                       unstarted ? fmt::format(" (not started: wetsweep --db {} resume {} runs it)",
                                               db, name)
                                 : "");
    out << study_eta(*store, id, root, workers) << "\n";
    // By default the runs that need a look (running, interrupted, failed), at most
    // kStatusLines of them; --runs pages through every unfinished run, pending ones too.
    std::vector<wetstore::RunRecord> listed;
    std::size_t more = 0;
    const std::size_t first = opt.list_runs ? static_cast<std::size_t>(opt.page - 1) * kStatusPage : 0;
    const std::size_t cap = opt.list_runs ? kStatusPage : kStatusLines;
    std::size_t seen = 0;
    std::vector<wetstore::RunRecord> candidates;  // without --runs: the few that need a look
    if (opt.list_runs) {
      candidates = store->runs(id);
    } else {
      for (const RunState state : {RunState::kRunning, RunState::kInterrupted, RunState::kFailed})
        for (auto& r : store->runs(id, state)) candidates.push_back(std::move(r));
    }
    for (auto& r : candidates) {
      if (r.state == RunState::kDone || (!opt.list_runs && r.state == RunState::kPending)) continue;
      if (seen++ < first) continue;
      if (listed.size() < cap) {
        listed.push_back(std::move(r));
      } else {
        ++more;
      }
    }
    for (const auto& r : listed) {
      std::string line = fmt::format("  {} {}, attempts {}", run_label(r),
                                     wetstore::to_string(r.state), r.attempts);
      if (r.state == RunState::kRunning) {
        line += running_checkpoint(root / r.run_id);
      } else if (r.state != RunState::kPending) {
        line += fmt::format(", checkpoint at step {}", r.last_checkpoint_step);
      }
      if (r.state == RunState::kRunning && r.job == kPoolJob) {
        line += "  in the pool of the packed allocations' pilots";
      } else if (r.state == RunState::kRunning && !r.job.empty()) {
        if (queue && queue->contains(r.job)) {
          line += fmt::format("  job {} {}", r.job, queue->at(r.job).state);
        } else if (queue) {
          line += fmt::format("  job {} has ended (wetsweep sync books it)", r.job);
        } else {
          line += fmt::format("  job {} (the queue did not answer: {})", r.job, queue_error);
        }
      }
      if (const auto p = read_progress(root / r.run_id)) {
        line += fmt::format(": {}, {:.3g} particle-steps/s", progress_label(*p),
                            p->particle_steps_per_second);
        // What is left of the planned steps at the speed it last ran (an upper bound: an early
        // stop or a ramp that stops at its transition ends sooner).
        line += fmt::format(", at most {} {}", format_duration(p->eta_seconds_at_most),
                            r.state == RunState::kRunning ? "to go" : "of work left");
      }
      // A running run's stored error is what ended its previous attempt, said as such.
      if (!r.error.empty()) {
        line += fmt::format("\n      {}{}", r.state == RunState::kRunning ? "previous attempt: " : "",
                            r.error.substr(0, 300));
      }
      out << line << "\n";
    }
    if (more > 0) {
      out << fmt::format("  ... {} more; wetsweep status {} --runs --page {} lists the next {}\n",
                         more, name, opt.list_runs ? opt.page + 1 : 1, kStatusPage);
    } else if (opt.list_runs && listed.empty() && opt.page > 1) {
      out << fmt::format("  (page {} is past the last unfinished run)\n", opt.page);
    }
  }
  return 0;
}

int print_results(const std::string& db, const std::string& study, Format format,
                  const std::string& wetsim, std::ostream& out, std::ostream& err) {
  auto store = open_existing(db);
  const std::int64_t id = study_or_throw(*store, study);
  const ResultsView view = gather_results(*store, id, study, reported_points(*store, id, wetsim));
  if (format == Format::kCsv || format == Format::kTrials || format == Format::kRunsCsv) {
    print_withheld(study, view.withheld, err);  // the CSV stays clean
  }
  switch (format) {
    case Format::kRunsCsv:
    case Format::kRunsJson:
    case Format::kRunsHistory:
      print_run_rows(view, format != Format::kRunsCsv, out,
                     format == Format::kRunsHistory ? store.get() : nullptr);
      break;
    case Format::kTrials:
      print_trials_csv(*store, id, view.withheld, out);
      break;
    case Format::kJson:
      print_results_json(view, out);
      break;
    case Format::kCsv:
      print_results_csv(view, out);
      break;
    case Format::kTable:
      print_results_table(view, out);
      break;
  }
  return view.withheld.empty() ? 0 : 1;
}

}  // namespace wetsweep
