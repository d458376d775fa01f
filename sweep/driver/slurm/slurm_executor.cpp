#include "driver/slurm/slurm_executor.h"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <regex>

#include "contract/fnv_hash.h"
#include "contract/run_folder_files.h"
#include "driver/executor.h"
#include "driver/slurm/slurm_batch.h"
#include "driver/slurm/slurm_queue.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using wetstore::RunRecord;

constexpr int kUnlimited = 1 << 20;  // the cluster queues what it cannot run yet
constexpr const char* kHost = "slurm";
constexpr const char* kRunsList = "runs.txt";  // task i runs the i-th run id
constexpr const char* kArrayScript = "array.sbatch";

// sbatch reads #SBATCH lines word by word and expands % in --output: a run folder path
// must be plain to appear there.
void check_plain_path(const fs::path& p) {
  static const std::regex kPlain(R"(^[A-Za-z0-9_./+,:=@-]+$)");
  if (!std::regex_match(p.string(), kPlain)) {
    throw ExecutorError(fmt::format(
        "{}: the Slurm backend needs a store folder whose path has no spaces, quotes, '%' or "
        "'$' (sbatch reads it from #SBATCH lines); move the store or use --db elsewhere",
        p.string()));
  }
}

class SlurmExecutor final : public Executor {
 public:
  SlurmExecutor(fs::path root, SlurmOptions options)
      : root_(std::move(root)), options_(std::move(options)), tag_(submission_tag(root_)) {}

  int capacity() const override { return kUnlimited; }
  int free_slots() const override { return kUnlimited; }
  bool outlives_driver() const override { return true; }
  std::string describe() const override {
    return fmt::format("Slurm (job arrays, {} tasks at once each)", options_.throttle);
  }
  void stop_all() override {}  // the jobs go on; the next driver takes them up again

  int room() override {
    if (!room_) room_ = cluster_.room_in_queue(options_.qos, room_limit_);
    return *room_;
  }
  std::string room_limit() const override { return room_limit_; }

  Started start(const std::vector<WorkerStart>& batch) override {
    check_plain_path(root_);
    std::map<int, std::vector<const WorkerStart*>> by_cpus;  // one array per core count
    for (const WorkerStart& w : batch) by_cpus[w.slots].push_back(&w);
    Started started;
    for (const auto& [cpus, group] : by_cpus) {
      std::size_t next = 0;
      for (const int n : array_chunks(static_cast<int>(group.size()), cluster_.max_array_size())) {
        std::vector<const WorkerStart*> chunk(group.begin() + next, group.begin() + next + n);
        next += static_cast<std::size_t>(n);
        try {
          for (WorkerPlace& p : submit(chunk, cpus)) started.places.push_back(std::move(p));
        } catch (const SubmitRefused& e) {
          (e.refusal.passes ? started.refused : started.error) =
              fmt::format("{}: {}", e.refusal.why, e.what());
          return started;  // the rest waits: the session backs off, or stops
        }
        if (room_) *room_ = std::max(0, *room_ - n);
      }
    }
    return started;
  }

  std::vector<WorkerEnd> poll() override {
    if (watched_.empty()) return {};
    const auto queued = cluster_.queued();
    std::vector<std::string> gone;
    for (const auto& [job, run] : watched_) {
      if (!queued.contains(job)) gone.push_back(job);
    }
    if (gone.empty()) return {};
    const auto ends = cluster_.ends(gone);
    std::vector<WorkerEnd> out;
    for (const std::string& job : gone) {
      WorkerEnd e;
      e.run_id = watched_.at(job);
      e.job = job;
      const auto it = ends.find(job);
      if (it == ends.end()) {
        e.lost = true;  // no record kept (accounting off, jobcomp elsewhere): the folder tells
      } else if (ended_by_cluster(it->second.state)) {
        e.cluster_end = it->second.state;
        e.code = it->second.exit_code;
      } else if (it->second.signal != 0) {
        e.signaled = true;
        e.code = it->second.signal;
      } else {
        e.code = it->second.exit_code;
      }
      watched_.erase(job);
      out.push_back(std::move(e));
    }
    return out;
  }

  std::vector<WorkerPlace> reattach(const std::vector<RunRecord>& running) override {
    const auto queued = cluster_.queued();
    std::map<std::string, std::string> job_of;  // by run
    // What the queue holds of this store's submissions, whatever the store recorded.
    const std::string prefix = "wetsweep-" + tag_ + "-";
    std::map<std::string, std::vector<std::string>> lists;  // by submission
    for (const auto& [job, task] : queued) {
      if (task.name.rfind(prefix, 0) != 0) continue;
      const auto underscore = job.find('_');
      if (underscore == std::string::npos) continue;
      const std::string submission = task.name.substr(prefix.size());
      if (!lists.contains(submission)) lists[submission] = read_list(submission);
      const auto& list = lists[submission];
      std::size_t index = 0;
      try {
        index = std::stoul(job.substr(underscore + 1));
      } catch (const std::exception&) {
        continue;
      }
      if (index < list.size()) job_of.emplace(list[index], job);
    }
    for (const RunRecord& r : running) {
      if (!r.job.empty()) job_of.emplace(r.run_id, r.job);  // ended: the first poll books it
    }
    std::vector<WorkerPlace> places;
    for (const auto& [run, job] : job_of) {
      watched_[job] = run;
      places.push_back({run, kHost, 0, job});
    }
    return places;
  }

 private:
  std::vector<std::string> read_list(const std::string& submission) const {
    std::ifstream f(root_ / "slurm" / submission / kRunsList);
    std::vector<std::string> ids;
    for (std::string id; std::getline(f, id);) ids.push_back(id);
    return ids;
  }

  // One array: its folder, each run's batch script, then sbatch.
  std::vector<WorkerPlace> submit(const std::vector<const WorkerStart*>& runs, int cpus) {
    const std::string name = fmt::format(
        "{:%Y%m%d-%H%M%S}-{}-{}",
        fmt::localtime(std::chrono::system_clock::to_time_t(std::chrono::system_clock::now())),
        ::getpid(), ++submissions_);
    const fs::path folder = root_ / "slurm" / name;
    fs::create_directories(folder / "tasks");
    std::string list;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const WorkerStart& w = *runs[i];
      check_plain_path(w.dir);
      write_backend_file(fs::path(w.dir) / wetcontract::kSlurmScriptFile,
                 slurm_batch_script(
                     options_, {"wetsim-" + w.run_id, w.dir, cpus, w.fresh_argv, w.resume_argv}));
      fs::create_directory_symlink(w.dir, folder / "tasks" / std::to_string(i));
      list += w.run_id + "\n";
    }
    // The list before sbatch: a driver killed right after sbatch finds the tasks through it.
    write_backend_file(folder / kRunsList, list);
    const SlurmArray array{"wetsweep-" + tag_ + "-" + name, folder.string(),
                           static_cast<int>(runs.size()), cpus};
    write_backend_file(folder / kArrayScript, slurm_array_script(options_, array));
    std::string id;
    try {
      id = cluster_.submit({}, (folder / kArrayScript).string());
    } catch (const SubmitRefused& e) {
      // Refused for certain: nothing of it is queued. An sbatch that did not answer may have
      // queued it all the same; its folder stays, so that the next pass's reattach (by job
      // name and runs.txt) finds its tasks before the runs are submitted again.
      if (!e.uncertain) fs::remove_all(folder);
      throw;
    }
    std::vector<WorkerPlace> places;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::string job = fmt::format("{}_{}", id, i);
      watched_[job] = runs[i]->run_id;
      places.push_back({runs[i]->run_id, kHost, 0, job});
    }
    return places;
  }

  fs::path root_;
  SlurmOptions options_;
  std::string tag_;
  SlurmCluster cluster_;
  std::map<std::string, std::string> watched_;  // run id by job
  int submissions_ = 0;
  std::optional<int> room_;  // read once a pass (a driver's pass makes a new executor)
  std::string room_limit_;
};

}  // namespace

std::unique_ptr<Executor> make_slurm_executor(const fs::path& root, const SlurmOptions& options) {
  if (options.pack.cpus > 0) return make_pack_executor(root, options);
  return std::make_unique<SlurmExecutor>(root, options);
}

std::vector<std::string> runs_still_queued(const fs::path& root,
                                           const std::vector<RunRecord>& runs) {
  std::vector<std::string> out = runs_in_pool(root, runs);
  bool any = false;
  for (const RunRecord& r : runs) any = any || !r.job.empty();
  if (!any) return out;
  const auto queued = SlurmCluster().queued();
  for (const RunRecord& r : runs) {
    if (!r.job.empty() && queued.contains(r.job)) out.push_back(r.run_id + " (job " + r.job + ")");
  }
  return out;
}

std::vector<int> array_chunks(int n, int max_array_size) {
  std::vector<int> sizes;
  const int most = std::max(1, max_array_size);
  for (int left = n; left > 0; left -= most) sizes.push_back(std::min(left, most));
  return sizes;
}

std::string submission_tag(const fs::path& root) {
  fs::path p = fs::weakly_canonical(root);
  if (!p.has_filename()) p = p.parent_path();              // "store/" is "store"
  const std::uint64_t h = wetcontract::fnv1a(p.string());  // the same on every build
  return fmt::format("{:08x}", h & 0xffffffffULL);
}

}  // namespace wetsweep
