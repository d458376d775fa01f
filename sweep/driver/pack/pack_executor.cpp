// The Slurm executor with packing (study key slurm.pack): runs go into the pool (pack_pool.h),
// and the executor keeps pilot allocations in the queue while ready runs wait, at most
// pack.allocations at once and one pending at a time. A run's worker "starts" when its task is
// offered; it ends when a pilot records its end, or when the pilot that claimed it has left the
// queue without recording one (lost: the run folder tells). Runs still in array tasks of an
// earlier, unpacked pass are left to the plain Slurm executor inside.
#include <fmt/chrono.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <optional>
#include <set>

#include "driver/executor.h"
#include "driver/pack/pack_pool.h"
#include "driver/slurm/slurm_batch.h"
#include "driver/slurm/slurm_executor.h"
#include "driver/slurm/slurm_queue.h"

namespace wetsweep {

namespace fs = std::filesystem;
using wetstore::RunRecord;

namespace {

constexpr int kUnlimited = 1 << 20;
constexpr const char* kPackHost = "slurm-pack";

std::string pilot_prefix(const fs::path& root) { return "wetpilot-" + submission_tag(root) + "-"; }

// The allocations of this store's pilots still in the queue: job id -> state.
std::map<std::string, std::string> pilot_jobs(const SlurmCluster& cluster, const fs::path& root) {
  std::map<std::string, std::string> out;
  const std::string prefix = pilot_prefix(root);
  for (const auto& [job, task] : cluster.queued()) {
    if (task.name.rfind(prefix, 0) == 0) out[job] = task.state;
  }
  return out;
}

std::string job_of_pilot(const std::string& pilot) { return pilot.substr(0, pilot.find('.')); }

class PackExecutor final : public Executor {
 public:
  PackExecutor(fs::path root, SlurmOptions options)
      : root_(std::move(root)),
        options_(std::move(options)),
        pool_(root_ / "slurm" / "pool"),
        arrays_(make_slurm_executor(root_, without_pack(options_))) {}

  int capacity() const override { return kUnlimited; }
  int free_slots() const override { return kUnlimited; }
  bool outlives_driver() const override { return true; }
  std::string describe() const override {
    return fmt::format("Slurm packed allocations ({} node(s) x {} CPUs, at most {} at once)",
                       options_.pack.nodes, options_.pack.cpus, options_.pack.allocations);
  }
  void stop_all() override {}  // the pilots go on; the next driver takes them up again

  Started start(const std::vector<WorkerStart>& batch) override {
    Started started;
    // Later passes after earlier ones, and within a pass in the session's order (costliest
    // first): the pilots take the ready runs by this number.
    long long seq = std::chrono::duration_cast<std::chrono::microseconds>(
                        std::chrono::system_clock::now().time_since_epoch())
                        .count();
    for (const WorkerStart& w : batch) {
      pool_.offer({w, w.expected_seconds, ""}, seq++);
      watched_.insert(w.run_id);
      started.places.push_back({w.run_id, kPackHost, 0, kPoolJob});
    }
    try {
      keep_allocations(!batch.empty());
    } catch (const SubmitRefused& e) {
      // The runs wait in the pool (their places hold): only the allocation was refused.
      (e.refusal.passes ? started.refused : started.error) =
          fmt::format("{}: {}", e.refusal.why, e.what());
    }
    return started;
  }

  std::vector<WorkerEnd> poll() override {
    std::vector<WorkerEnd> out = arrays_->poll();
    // In the order a run moves (ready -> claimed -> ended), so that none is missed; the queue
    // once, for this look and for keep_allocations.
    const auto ready_list = pool_.ready_runs();
    std::optional<std::map<std::string, std::string>> alive;
    if (!watched_.empty()) {
      const std::set<std::string> ready(ready_list.begin(), ready_list.end());
      const auto claims = pool_.claims();
      const auto ends = pool_.ends();
      alive = pilot_jobs(cluster_, root_);
      std::set<std::string> done;
      for (const PoolEnd& e : ends) {
        if (!watched_.contains(e.run_id)) continue;  // booked before (a driver killed after)
        WorkerEnd w;
        w.run_id = e.run_id;
        w.signaled = e.signaled;
        w.code = e.code;
        w.job = e.job;
        w.host = e.host;
        out.push_back(w);
        done.insert(e.run_id);
      }
      std::map<std::string, std::string> claimed_by;
      for (const auto& [pilot, run] : claims) claimed_by[run] = pilot;
      for (const std::string& run : watched_) {
        if (done.contains(run) || ready.contains(run)) continue;
        const auto c = claimed_by.find(run);
        if (c != claimed_by.end() && alive->contains(job_of_pilot(c->second))) continue;
        // Its pilot has gone without a word (node failure, kill -9), or it is nowhere.
        WorkerEnd w;
        w.run_id = run;
        w.lost = true;
        if (c != claimed_by.end()) {
          w.job = job_of_pilot(c->second);
          for (const PilotRecord& p : pool_.pilots()) {  // its record names its node
            if (p.pilot == c->second) w.host = p.host;
          }
          pool_.drop_claim(c->second, run);
        }
        out.push_back(w);
        done.insert(run);
      }
      for (const std::string& run : done) {
        watched_.erase(run);
        pool_.drop_end(run);  // the session books it now, before this executor's next poll
      }
    }
    try {
      // Runs that wait after an allocation ended get another one.
      keep_allocations(!ready_list.empty(), std::move(alive));
    } catch (const SubmitRefused& e) {
      if (!out.empty()) return out;  // book these first; the next pass asks again
      throw ExecutorError(fmt::format("sbatch refused a pilot allocation: {}: {}", e.refusal.why,
                                      e.what()));
    }
    return out;
  }

  std::vector<WorkerPlace> reattach(const std::vector<RunRecord>& running) override {
    std::vector<RunRecord> in_arrays;
    std::vector<WorkerPlace> places;
    for (const RunRecord& r : running) {
      if (r.job == kPoolJob) {
        watched_.insert(r.run_id);
        places.push_back({r.run_id, kPackHost, 0, kPoolJob});
      } else {
        in_arrays.push_back(r);
      }
    }
    for (WorkerPlace& p : arrays_->reattach(in_arrays)) places.push_back(std::move(p));
    return places;
  }

 private:
  static SlurmOptions without_pack(SlurmOptions o) {
    o.pack = SlurmPack{};
    return o;
  }

  // While runs wait in the pool: an allocation more if none is pending and fewer than
  // pack.allocations are queued or running (`alive`: the pilots' jobs in the queue, if read).
  void keep_allocations(bool runs_wait,
                        std::optional<std::map<std::string, std::string>> alive = std::nullopt) {
    if (!runs_wait) return;
    if (!alive) alive = pilot_jobs(cluster_, root_);
    int pending = 0;
    for (const auto& [job, state] : *alive) pending += state == "PENDING";
    if (pending > 0 || static_cast<int>(alive->size()) >= options_.pack.allocations) return;
    submit_allocation();
  }

  void submit_allocation() {
    const std::string name = fmt::format(
        "{:%Y%m%d-%H%M%S}-{}-{}",
        fmt::localtime(std::chrono::system_clock::to_time_t(std::chrono::system_clock::now())),
        ::getpid(), ++submissions_);
    const fs::path logs = pool_.folder() / "logs";
    fs::create_directories(logs);
    SlurmPilotAllocation a;
    a.job_name = pilot_prefix(root_) + name;
    a.wetsweep = fs::read_symlink("/proc/self/exe").string();
    // Installed again while this driver runs (an upgrade, a rebuild): the path holds the new one.
    constexpr std::string_view kDeleted = " (deleted)";
    if (a.wetsweep.ends_with(kDeleted)) a.wetsweep.resize(a.wetsweep.size() - kDeleted.size());
    a.pool = pool_.folder().string();
    a.log_folder = logs.string();
    a.walltime_seconds = slurm_time_seconds(options_.time_limit);
    const fs::path script = pool_.folder() / "allocations" / (name + ".sbatch");
    fs::create_directories(script.parent_path());
    write_backend_file(script, slurm_pilot_script(options_, a));
    cluster_.submit({}, script.string());
  }

  fs::path root_;
  SlurmOptions options_;
  PackPool pool_;
  std::unique_ptr<Executor> arrays_;  // runs still in the array tasks of an unpacked pass
  SlurmCluster cluster_;
  std::set<std::string> watched_;  // runs handed to the pool
  int submissions_ = 0;
};

}  // namespace

std::unique_ptr<Executor> make_pack_executor(const fs::path& root, const SlurmOptions& options) {
  return std::make_unique<PackExecutor>(root, options);
}

void close_pool(const fs::path& root) {
  const fs::path folder = root / "slurm" / "pool";
  if (fs::exists(folder)) PackPool(folder).close();
}

std::vector<std::string> runs_in_pool(const fs::path& root, const std::vector<RunRecord>& runs) {
  std::vector<std::string> out;
  std::vector<const RunRecord*> pack;
  for (const RunRecord& r : runs) {
    if (r.job == kPoolJob) pack.push_back(&r);
  }
  if (pack.empty()) return out;
  PackPool pool(root / "slurm" / "pool");
  // A run still waiting in the pool is taken back out of it (a pilot that claims it at this
  // instant wins, and the run counts as running there).
  for (const RunRecord* r : pack) pool.withdraw(r->run_id);
  std::set<std::string> ids;
  for (const RunRecord* r : pack) ids.insert(r->run_id);
  const auto alive = pilot_jobs(SlurmCluster(), root);
  for (const auto& [pilot, run] : pool.claims()) {
    if (ids.contains(run) && alive.contains(job_of_pilot(pilot))) {
      out.push_back(run + " (pilot " + pilot + ")");
    }
  }
  return out;
}

}  // namespace wetsweep
