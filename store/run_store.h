// The SQLite store of studies, runs and results (docs/architecture.md, "The store"). The driver is
// its only writer; workers never touch it. Every write is one BEGIN IMMEDIATE transaction on a
// database in WAL mode with synchronous = FULL, so a crash at any instant leaves the last
// committed state. The schema is versioned (PRAGMA user_version) and migrated forward on
// open; a database of a newer schema, or one on a network file system, is refused.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "schema_version.h"
#include "state_point.h"
#include "store_error.h"

namespace wetstore {

enum class RunState { kPending, kRunning, kInterrupted, kDone, kFailed };
const char* to_string(RunState s);
RunState run_state_from(std::string_view s);  // throws StoreError on an unknown name

// A bisection chain is open while it plans trials, closed once high - low <= tolerance, and
// failed when a trial failed or no bracket was found (a relaunch reopens it).
enum class ChainState { kOpen, kClosed, kFailed };
const char* to_string(ChainState s);
ChainState chain_state_from(std::string_view s);  // throws StoreError on an unknown name

struct RunRecord {
  std::string run_id;      // 16 hex digits: hash of the canonical spec
  std::string spec_json;   // the canonical spec (its folder is the store's folder / run_id)
  std::string point_json;  // the study's label of the point: axis values but the seed, sorted keys
  StatePoint state_point;
  double cost = 0;  // N x planned steps: the costliest runs start first
  RunState state = RunState::kPending;
  int attempts = 0;  // worker starts so far
  std::int64_t last_checkpoint_step = 0;
  std::string host;       // where it runs or ran
  std::int64_t pid = 0;   // its worker process while running (local)
  std::string job;        // its batch job ("1234_5") of the latest attempt on a cluster
  double started_at = 0;  // unix seconds of the latest start
  double finished_at = 0;
  double wall_seconds = 0;
  std::int64_t exit_code = 0;
  std::string error;  // why it failed (or why the last attempt failed)
  int threads = 1;    // the cores it occupies (numerics.threads, from wetsim's answer)
  // The forcing time its last stage runs at most (tau), from wetsim's answer: a bisection
  // trial's length.
  double final_stage_duration = 0;
  std::int64_t seed = 0;  // of its preparation (preparation.seed), from wetsim's answer
  friend bool operator==(const RunRecord&, const RunRecord&) = default;
};

// One attempt of a run (schema 9): where and when it ran and how it ended.
struct Attempt {
  int attempt = 0;      // 1, 2, ... as runs.attempts counts them
  std::string backend;  // local or slurm
  std::string host;
  std::int64_t pid = 0;  // local: the worker process
  std::string job;       // slurm: "1234_5"
  double started_at = 0, ended_at = 0;  // unix seconds; ended_at 0 while it runs
  std::string end_state;  // the state the driver booked at its end ("" while it runs)
  std::int64_t exit_code = 0;
  std::string reason;  // why it ended so (empty for done)
  std::int64_t step = 0;  // the checkpoint step reached
  std::string build;      // what made it, as JSON (contract/build_record.h); "" if not reported
};

struct CriticalValue {
  double estimate = 0, low = 0, high = 0;
};

struct RunResult {
  std::string run_id;
  std::string outcome;  // fluid, arrested or undetermined (failed runs have no result row)
  std::optional<CriticalValue> F_s, F_f;
  double particle_steps_per_second = 0;
  std::string result_json;  // result.json as the worker wrote it
  // The run folder's files as ingested (name, size, mtime of each), so that a report can tell
  // a folder that has not changed since from one it must verify again; "" for none.
  std::string files_stamp;
};

struct PointSummary {  // one state point of a study: mean, standard error, n over its runs
  std::string point_json;
  StatePoint state_point;
  int n_Fs = 0;
  double Fs_mean = 0, Fs_se = 0;  // se = sample standard deviation / sqrt(n); 0 when n < 2
  int n_Ff = 0;
  double Ff_mean = 0, Ff_se = 0;
};

// One chain of an F_s bisection: a state point and seed, its bracket [low, high] (arrested
// at low, fluid at high once verified), and how it ended.
struct BisectionChain {
  std::string chain;       // key within the study (see bisection_plan.h)
  std::string point_json;  // the study's label of the point, as the runs' point_json
  std::int64_t seed = 0;
  StatePoint state_point;
  int trials_per_round = 1;
  double tolerance = 0;
  double low = 0, high = 0;
  ChainState state = ChainState::kOpen;
  int rounds = 0;    // rounds of trials planned so far
  std::string note;  // why it failed, or what was odd (non-monotone trials)

  // The F_s a closed chain gives: the middle of its bracket.
  double midpoint() const { return 0.5 * (low + high); }
};

// The chains of a sequential design (measurement "F_s_design") are its seeds; their key starts
// with this. Their point's F_s comes from the threshold estimate over all of them, so the
// point summaries leave them out (a midpoint per seed would mean nothing for a seed with one
// trial).
inline constexpr std::string_view kDesignChainPrefix = "design/";
// A new store's run folders: <store path> + this ("runs/wetsweep.sqlite.runs/"), so that two
// stores in one folder never mix their runs and a store's folder holds nothing unexpected.
inline constexpr const char* kRunsFolderSuffix = ".runs";

struct BisectionTrial {
  std::string run_id;
  double F_e = 0;
  int round = 0;
  int extension = 0;  // 0: the trial as planned; k: its duration doubled k times
};

// A run that goes on from another run's continuation state (wetsim run --continue-from).
struct Continuation {
  std::string run_id;
  std::string source_run_id;
  int extension = 0;
};

// A fluidization branch: a run started from a stored snapshot of its parent run.
struct Branch {
  std::string run_id;
  std::string parent_run_id;
  std::string snapshot_file;  // as the branch's spec names it (relative to its folder)
  std::int64_t snapshot_frame = -1;
  int branch = 0;  // index among the parent's branches
};

class Store {
 public:
  // Opens (creating if missing) and migrates to kSchemaVersion. Refuses a database whose
  // user_version is newer than kSchemaVersion, or whose folder is on a network file system
  // (NFS, SMB/CIFS, FUSE, Lustre, GPFS, Ceph, 9P, AFS), with a StoreError naming the file.
  static std::unique_ptr<Store> open(const std::string& path);
  // For tests of the migrations: creates a database at an older schema version.
  static std::unique_ptr<Store> create_at_version(const std::string& path, int version);
  ~Store();
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  const std::string& path() const { return path_; }
  // The folder of the run folders (DIR/<run id>/), absolute: the one set, else <store>.runs/
  // beside the store (kRunsFolderSuffix), else, for a store made before that default, the
  // store's own folder. set_runs_folder records it; a store keeps it for good, since its run
  // folders are there (a different one throws StoreError naming both).
  std::string runs_folder() const;
  void set_runs_folder(const std::string& folder);
  int schema_version() const;
  // What else belongs to the store as a whole (the driver's back-off from a refusing batch
  // system, say), as text by key; "runs_folder" is set_runs_folder's alone.
  std::optional<std::string> setting(const std::string& key) const;
  void set_setting(const std::string& key, const std::string& value);
  void erase_setting(const std::string& key);

  // Runs body inside BEGIN IMMEDIATE ... COMMIT (ROLLBACK if it throws). Nested calls join
  // the outer transaction. Every write method below opens its own if none is active.
  void transaction(const std::function<void()>& body);

  std::int64_t upsert_study(const std::string& name, const std::string& definition_json);
  std::optional<std::int64_t> study_id(const std::string& name) const;
  std::vector<std::string> study_names() const;
  std::string study_definition(const std::string& name) const;  // throws if unknown
  // The backend a study was last driven on ("local", "slurm") and its options (JSON).
  void set_study_backend(std::int64_t study, const std::string& backend,
                         const std::string& options_json);
  std::pair<std::string, std::string> study_backend(std::int64_t study) const;

  // Removes the study: its links, bisection chains and trials, point summaries, and the runs
  // no other study has and no remaining run starts from (with their results, branch and
  // continuation rows). Returns those runs' ids (their folders are the caller's to remove).
  std::vector<std::string> forget_study(std::int64_t study);

  bool insert_run(const RunRecord& r);  // INSERT OR IGNORE: false if the id exists already
  // Idempotent. `point` is the run's state point in this study (default: the point it was
  // registered with); runs(study) and the point summaries use the link's point.
  void link_run(std::int64_t study, const std::string& run_id,
                const std::optional<std::string>& point = std::nullopt);
  // Forgets which runs a study has (the runs and their results stay in the store): a
  // relaunch then links exactly the runs of the study's current definition.
  void unlink_all_runs(std::int64_t study);
  std::optional<RunRecord> run(const std::string& run_id) const;
  // Runs of a study (or all), optionally in one state, ordered by cost descending.
  std::vector<RunRecord> runs(std::optional<std::int64_t> study,
                              std::optional<RunState> state = std::nullopt) const;
  std::map<RunState, int> counts(std::optional<std::int64_t> study) const;
  // The summed cost (N x planned steps) of a study's runs in each state, in SQL: the share of
  // a study's work done weighs an L = 120 run as the 40 L = 18 runs it costs, not as one.
  std::map<RunState, double> costs(std::int64_t study) const;
  // A study's wall seconds over all its runs and the cost (N x planned steps) of its pending
  // ones, summed in SQL: status reads them without loading 10^5 runs.
  struct Totals {
    double wall_seconds = 0, pending_cost = 0;
  };
  Totals totals(std::int64_t study) const;
  // Over the finished runs of a study (or of the store) with a measured speed: their
  // particle-steps (speed x wall seconds), their wall seconds and how many they are.
  struct Throughput {
    double particle_steps = 0, wall_seconds = 0;
    int runs = 0;
  };
  Throughput throughput(std::optional<std::int64_t> study) const;

  // Every attempt of the run since schema 9, oldest first.
  std::vector<Attempt> attempts(const std::string& run_id) const;

  // State transitions. mark_running increments attempts and records host, pid (0 for none),
  // started_at and the batch job ("" for none), and opens the attempt's record; mark_state and
  // store_result close it with the state booked, the exit code, the reason and the step.
  void mark_running(const std::string& run_id, const std::string& host, std::int64_t pid,
                    double started_at, const std::string& job = "");
  // Where the latest attempt ran, once known after its start: a packed run is handed to a
  // pool and its pilot's host and allocation are known only at its end.
  void place_attempt(const std::string& run_id, const std::string& host, const std::string& job);
  // What made the latest attempt (a BuildRecord as JSON text), as its worker reported it.
  void record_attempt_build(const std::string& run_id, const std::string& build_json);
  // Any other state; pid is cleared; error, exit code, checkpoint step and wall time recorded.
  void mark_state(const std::string& run_id, RunState state, const std::string& error,
                  std::int64_t exit_code, std::int64_t last_checkpoint_step, double wall_seconds,
                  double finished_at);
  // Stores the result and marks the run done, in one transaction.
  void store_result(const RunResult& result, std::int64_t last_checkpoint_step, double wall_seconds,
                    double finished_at);
  std::optional<RunResult> result(const std::string& run_id) const;
  std::vector<RunResult> results(std::int64_t study) const;

  // Bisection chains (schema v3). upsert_chain inserts or replaces by (study, chain).
  void upsert_chain(std::int64_t study, const BisectionChain& c);
  std::vector<BisectionChain> chains(std::int64_t study) const;  // ordered by point, seed
  void add_trial(std::int64_t study, const std::string& chain, const BisectionTrial& t);
  std::vector<BisectionTrial> trials(std::int64_t study, const std::string& chain) const;
  void add_continuation(const Continuation& c);
  std::optional<Continuation> continuation(const std::string& run_id) const;

  // Fluidization branches (schema v3). add_branch is idempotent (INSERT OR IGNORE).
  void add_branch(const Branch& b);
  std::vector<Branch> branches_of(const std::string& parent_run_id) const;  // by index
  std::optional<Branch> branch(const std::string& run_id) const;
  // The branches and continuations among a study's runs, by run id: one query each, for
  // reports over 10^5 runs (a lookup per run prepared a statement per run).
  std::map<std::string, Branch> branches_in(std::int64_t study) const;
  std::map<std::string, Continuation> continuations_in(std::int64_t study) const;

  // Recomputes the per-state-point table of a study from its runs' results, and from its
  // closed bisection chains (each gives one F_s: the midpoint of its bracket).
  void refresh_points(std::int64_t study);
  // Moving studies between stores (run_store_move.cpp; wetsweep archive and restore).
  // snapshot_studies writes to `path` (which must not exist) a store of this schema holding
  // only the named studies' rows: studies, their links, runs (and the runs they start from),
  // results, attempts, continuations, branches, bisection chains and trials; not the point
  // summaries (derived) nor the settings (this store's own). One read transaction: the rows
  // are those of one instant, while a driver goes on writing.
  void snapshot_studies(const std::vector<std::string>& names, const std::string& path) const;
  // What stands in the way of importing `snapshot` (a store file, at this schema): a study of
  // the same name with another definition, a run or chain both hold at another stage. Each
  // problem names the study, run or chain; empty: none.
  std::vector<std::string> import_problems(const std::string& snapshot) const;
  // The snapshot's runs this store holds already (they are kept as they are here).
  std::vector<std::string> snapshot_runs_known(const std::string& snapshot) const;
  struct ImportSummary {
    int studies_added = 0;
    std::vector<std::int64_t> studies;       // here: every study the snapshot held
    std::vector<std::string> runs_added;     // new here
    std::vector<std::string> runs_interrupted;  // among them: running where the archive was made
    int runs_skipped = 0;                    // held here already
  };
  // Imports the snapshot in one transaction (nothing if it throws): new studies get an id,
  // one of the same name and definition takes the snapshot's runs and chains beside its own;
  // runs held already stay as they are; a run that was running comes in as interrupted, its
  // open attempt closed with `note`; `runs_folder`, if given, is set first (as
  // set_runs_folder); `then` runs inside the same transaction, after the rows
  // (what it writes commits or rolls back with them). Throws StoreError on any
  // import_problems. Not inside another transaction (the snapshot is attached first).
  ImportSummary import_studies(const std::string& snapshot, const std::string& note,
                               const std::optional<std::string>& runs_folder = std::nullopt,
                               const std::function<void(const ImportSummary&)>& then = {});
  // A result's stamp after its folder moved (restore places the files anew).
  void set_result_stamp(const std::string& run_id, const std::string& stamp);
  // What PRAGMA integrity_check finds wrong with the database file (empty: nothing).
  std::vector<std::string> integrity_problems() const;
  std::vector<PointSummary> points(std::int64_t study) const;
  // The same summaries computed afresh without the runs in `withheld` (and without the chains
  // with a trial among them), for results that leave out runs whose files fail verification.
  std::vector<PointSummary> points_without(std::int64_t study,
                                           const std::set<std::string>& withheld) const;

 private:
  struct Impl;
  explicit Store(std::string path, std::unique_ptr<Impl> impl);
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

// The statfs magic of the folder holding `path` names a network file system (exposed for
// tests; open() uses it).
bool on_network_file_system(const std::string& path, std::string* fs_name = nullptr);

}  // namespace wetstore
