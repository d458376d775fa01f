// The pool through which the driver hands runs to the pilots of packed Slurm allocations, on
// the shared file system (RUNS/slurm/pool/). The driver stays the store's only writer; the pool
// holds files only, each written whole (a temporary file, then rename) and moved one way:
//
//   ready/SEQ-RUN.json          a run to start: the driver writes it (SEQ orders the pilots'
//                               picks: earlier passes first, costliest first within a pass)
//   claimed/PILOT/SEQ-RUN.json  a pilot took it, by renaming it out of ready/ (rename is atomic:
//                               of two pilots, one wins)
//   ended/RUN.json              how its worker ended; written before the claim is removed
//   pilots/PILOT.json           what a pilot did: its allocation, CPUs, start and end, and the
//                               core-seconds its runs used (the packing efficiency)
//   closed                      the driver has no more work: an idle pilot ends at once instead
//                               of waiting idle_seconds (the next offer removes it)
//
// A file moves ready -> claimed -> ended, so a reader that looks in that order never misses a
// run that is in one of them. A claim of a pilot whose allocation has left the queue is a run
// whose worker died with it (scancel's TERM is forwarded, and such runs end 75 like any other;
// a node failure or kill -9 leaves the claim): the run folder tells what is left.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "driver/executor.h"

namespace wetsweep {

// The job the store records for a run handed to the pool: its pilot is not known until one
// claims it (the pilot's log and ended/RUN.json name the allocation).
inline constexpr const char* kPoolJob = "pack";

struct PoolTask {
  WorkerStart worker;
  double expected_seconds = -1;  // at the store's measured speed; -1: not known
  std::string file;              // its name in ready/ or claimed/PILOT/
};

struct PoolEnd {
  std::string run_id;
  std::string pilot, job, host;  // who ran it, in which allocation
  bool signaled = false;
  int code = 0;
  double started_at = 0, ended_at = 0;
};

struct PilotRecord {
  std::string pilot;  // "JOB.PROCID": the allocation's job and the pilot's node index
  std::string job, host;
  int cpus = 0;
  double started_at = 0, updated_at = 0;
  std::optional<double> ended_at;
  double busy_core_seconds = 0;  // sum over its runs of cores x wall seconds
  int runs_started = 0, runs_ended = 0;
  std::string why_ended;  // "no work left", "the allocation's warning signal", ...
};

class PackPool {
 public:
  explicit PackPool(std::filesystem::path folder);  // RUNS/slurm/pool; made if missing
  const std::filesystem::path& folder() const { return folder_; }

  // The driver's side.
  void offer(const PoolTask& task, long long seq);
  std::vector<std::string> ready_runs() const;                  // run ids, in ready/
  std::vector<std::pair<std::string, std::string>> claims() const;  // (pilot, run id)
  std::vector<PoolEnd> ends() const;
  void drop_end(const std::string& run_id);
  void drop_claim(const std::string& pilot, const std::string& run_id);
  void withdraw(const std::string& run_id);  // out of ready/ (a run that is to run elsewhere)
  std::vector<PilotRecord> pilots() const;
  void close();  // no run of the store is open: no more work is coming

  // The pilot's side.
  std::vector<std::string> ready_files() const;  // in SEQ order
  std::optional<PoolTask> read_ready(const std::string& file) const;  // nullopt: gone or damaged
  bool claim(const PoolTask& task, const std::string& pilot);  // false: another pilot won
  void unclaim(const PoolTask& task, const std::string& pilot);  // back to ready/
  void record_end(const PoolEnd& end, const std::string& claimed_file);
  void record_pilot(const PilotRecord& record);
  bool closed() const;

 private:
  std::filesystem::path folder_;
};

// What a pilot should do with a ready run, given the time left before its allocation's warning
// signal: start it, or leave it for the next allocation. A run whose expected time is not
// known is started (it checkpoints at the signal if it must).
enum class PilotChoice { kStart, kStartLate, kLeave };
PilotChoice choose_for_time_left(double expected_seconds, double seconds_to_warning,
                                 bool start_late);

// The packing efficiency of `pilots`: core-seconds of their runs over core-seconds they held
// (cpus x their lifetime: to their last record for one still running, or killed before it
// could write its end; a pilot writes its record at least every 30 s); nullopt with none.
struct PackingEfficiency {
  int allocations = 0;
  double busy_core_seconds = 0, held_core_seconds = 0;
  double fraction() const { return held_core_seconds > 0 ? busy_core_seconds / held_core_seconds : 0; }
};
std::optional<PackingEfficiency> packing_efficiency(const std::vector<PilotRecord>& pilots);

}  // namespace wetsweep
