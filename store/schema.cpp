#include "schema.h"

#include <fmt/format.h>

#include <array>

#include "schema_version.h"

namespace wetstore {
namespace {

// Version 1: studies, their runs and the runs' results. A run belongs to every study that
// expands to it (study_runs), since its id is the hash of its spec and two studies may share
// it. The state CHECK keeps a typo in the driver from inventing a sixth state.
constexpr std::string_view kV1 = R"sql(
CREATE TABLE studies (
  id INTEGER PRIMARY KEY,
  name TEXT UNIQUE NOT NULL,
  definition TEXT NOT NULL,
  created_at REAL,
  updated_at REAL
);
CREATE TABLE runs (
  run_id TEXT PRIMARY KEY,
  spec TEXT NOT NULL,
  dir TEXT NOT NULL,
  point TEXT NOT NULL,
  phi REAL,
  epsilon REAL,
  L REAL,
  cost REAL,
  state TEXT NOT NULL
    CHECK (state IN ('pending', 'running', 'interrupted', 'done', 'failed')),
  attempts INTEGER NOT NULL DEFAULT 0,
  last_checkpoint_step INTEGER DEFAULT 0,
  host TEXT,
  pid INTEGER,
  started_at REAL,
  finished_at REAL,
  wall_seconds REAL DEFAULT 0,
  exit_code INTEGER DEFAULT 0,
  error TEXT
);
CREATE TABLE study_runs (
  study_id INTEGER REFERENCES studies(id),
  run_id TEXT REFERENCES runs(run_id),
  PRIMARY KEY (study_id, run_id)
);
CREATE TABLE results (
  run_id TEXT PRIMARY KEY REFERENCES runs(run_id),
  status TEXT,
  Fs REAL,
  Fs_low REAL,
  Fs_high REAL,
  Ff REAL,
  Ff_low REAL,
  Ff_high REAL,
  particle_steps_per_second REAL,
  result_json TEXT
);
)sql";

// Version 2: per-state-point summaries (mean, standard error, n of F_s and F_f over the
// seeds), so that status and results queries need not re-aggregate; and an index for the
// scheduler's "next pending run" and the status counts.
constexpr std::string_view kV2 = R"sql(
CREATE TABLE state_points (
  study_id INTEGER REFERENCES studies(id),
  point TEXT,
  phi REAL,
  epsilon REAL,
  L REAL,
  n_Fs INTEGER,
  Fs_mean REAL,
  Fs_se REAL,
  n_Ff INTEGER,
  Ff_mean REAL,
  Ff_se REAL,
  PRIMARY KEY (study_id, point)
);
CREATE INDEX runs_by_state ON runs(state);
)sql";

// Version 3: the adaptive measurements. A bisection chain (one state point and seed of an
// "F_s_bisection" study) keeps its bracket and its trials (fixed-force runs, by round); a
// fluidization branch keeps the run and the snapshot it started from, so every F_f can be
// traced to the solidified state it measured.
constexpr std::string_view kV3 = R"sql(
CREATE TABLE bisection_chains (
  study_id INTEGER REFERENCES studies(id),
  chain TEXT NOT NULL,
  point TEXT NOT NULL,
  seed INTEGER,
  phi REAL,
  epsilon REAL,
  L REAL,
  trials_per_round INTEGER NOT NULL,
  tolerance REAL NOT NULL,
  low REAL NOT NULL,
  high REAL NOT NULL,
  state TEXT NOT NULL CHECK (state IN ('open', 'closed', 'failed')),
  rounds INTEGER NOT NULL DEFAULT 0,
  note TEXT,
  PRIMARY KEY (study_id, chain)
);
CREATE TABLE bisection_trials (
  study_id INTEGER REFERENCES studies(id),
  chain TEXT NOT NULL,
  run_id TEXT REFERENCES runs(run_id),
  F_e REAL NOT NULL,
  round INTEGER NOT NULL,
  PRIMARY KEY (study_id, chain, run_id)
);
CREATE TABLE branches (
  run_id TEXT PRIMARY KEY REFERENCES runs(run_id),
  parent_run_id TEXT NOT NULL REFERENCES runs(run_id),
  snapshot_file TEXT NOT NULL,
  snapshot_frame INTEGER NOT NULL,
  branch INTEGER NOT NULL
);
CREATE INDEX branches_by_parent ON branches(parent_run_id);
)sql";

// Version 4: the state point belongs to the link of a run to a study, not to the run. A run
// shared by two studies (the same spec: a bisection trial of fig3 that fig6 plans too) was
// labelled with the point of whichever study registered it first, and then showed up in the
// other study under a foreign, empty point. Existing links take the run's point.
constexpr std::string_view kV4 = R"sql(
ALTER TABLE study_runs ADD COLUMN point TEXT;
UPDATE study_runs SET point = (SELECT point FROM runs WHERE runs.run_id = study_runs.run_id);
)sql";

// Version 5: extensions of bisection trials. A fluid trial below an arrested one is not
// trusted ("not arrested yet"): it is continued for twice its duration, as a new run whose
// spec is the trial's with the longer duration and which starts from the trial's
// continuation state. `continuations` keeps that provenance per run (its source run and how
// many extensions deep it is); a trial row carries its extension number.
constexpr std::string_view kV5 = R"sql(
CREATE TABLE continuations (
  run_id TEXT PRIMARY KEY REFERENCES runs(run_id),
  source_run_id TEXT NOT NULL REFERENCES runs(run_id),
  extension INTEGER NOT NULL
);
ALTER TABLE bisection_trials ADD COLUMN extension INTEGER NOT NULL DEFAULT 0;
)sql";

// Version 6: runs.dir goes. It kept the absolute run folder at registration, and nothing
// read it: the driver, the reports and the figures all find a run's folder as the store's
// folder / run_id, which stays right when a store is moved or copied, where the stored path
// would point at the old place. (DROP COLUMN needs SQLite 3.35.)
constexpr std::string_view kV6 = R"sql(
ALTER TABLE runs DROP COLUMN dir;
)sql";

// Version 7: where a run executes. A run on a batch system keeps its job ("1234_5": array
// job and task) while it runs there, so that a driver started later, in another shell or
// from cron, finds it again; a study keeps the backend it was last driven on and that
// backend's options (the study's "slurm" block with the command line's overrides), so that
// `wetsweep sync` submits exactly as the launch did. `settings` keeps what belongs to the
// store as a whole: where its run folders are (on a cluster, a shared file system, while the
// store itself stays on the driver's local disk).
constexpr std::string_view kV7 = R"sql(
CREATE TABLE settings (key TEXT PRIMARY KEY, value TEXT NOT NULL);
ALTER TABLE runs ADD COLUMN job TEXT;
ALTER TABLE studies ADD COLUMN backend TEXT NOT NULL DEFAULT 'local';
ALTER TABLE studies ADD COLUMN backend_options TEXT NOT NULL DEFAULT '{}';
)sql";

// Version 8: the driver stops reading specs (wetsim's answer to `spec --batch` tells it what
// it needs). A run keeps the cores it occupies (numerics.threads), which the scheduler read
// from the stored spec, the time its last stage runs at most, which the F_s estimate read as
// a bisection trial's length (earlier runs take their last stage's duration: a trial's stage
// is fixed; a ramp's gets 0, which no trial has), and its preparation's seed, which the
// reports read. A result keeps the run's outcome (fluid, arrested, undetermined: its
// last step's verdict) instead of the status of result.json format 1, which said "done" for
// a fluid fixed-force run and for every finished ramp; the rows of earlier runs take their
// last step's verdict from the result.json the store kept.
constexpr std::string_view kV8 = R"sql(
ALTER TABLE runs ADD COLUMN threads INTEGER NOT NULL DEFAULT 1;
UPDATE runs SET threads = COALESCE(
  CASE WHEN json_valid(spec) THEN json_extract(spec, '$.numerics.threads') END, 1);
ALTER TABLE runs ADD COLUMN final_stage_duration REAL NOT NULL DEFAULT 0;
UPDATE runs SET final_stage_duration = COALESCE(
  CASE WHEN json_valid(spec) THEN json_extract(spec, '$.forcing.schedule[#-1].duration') END, 0);
ALTER TABLE runs ADD COLUMN seed INTEGER NOT NULL DEFAULT 0;
UPDATE runs SET seed = COALESCE(
  CASE WHEN json_valid(spec) THEN json_extract(spec, '$.preparation.seed') END, 0);
ALTER TABLE results RENAME COLUMN status TO outcome;
UPDATE results SET outcome = COALESCE(
  CASE WHEN json_valid(result_json) THEN json_extract(result_json, '$.final_state') END,
  CASE outcome WHEN 'done' THEN 'fluid' ELSE outcome END);
)sql";

// Version 9: every attempt of every run on record, not only their count: where it ran (the
// backend, host, pid or Slurm job), when it started and ended, how the driver booked its end
// (done, interrupted, failed, pending again), the exit code, why (the error text, with
// Slurm's end state and reason where the cluster ended it) and the checkpoint step reached.
// Attempts made before this version are not known (runs.attempts still counts them).
constexpr std::string_view kV9 = R"sql(
CREATE TABLE attempts (
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  attempt INTEGER NOT NULL,
  backend TEXT NOT NULL,
  host TEXT,
  pid INTEGER,
  job TEXT,
  started_at REAL NOT NULL,
  ended_at REAL,
  end_state TEXT,
  exit_code INTEGER,
  reason TEXT,
  step INTEGER,
  PRIMARY KEY (run_id, attempt)
);
)sql";

// Version 10: a result keeps the stamp of its run folder's files at ingest (name, size and
// modification time of spec.json, run.h5 and result.json) and of its own row (a checksum the
// driver computes): a report verifies again only the runs whose stamp changed (and those
// ingested before, which have none), so that it reads 10^5 runs in seconds; `verify` still
// reads every byte.
constexpr std::string_view kV10 = R"sql(
ALTER TABLE results ADD COLUMN files_stamp TEXT;
)sql";

// Version 11: covering indexes for what status sums over a study (counts per state, wall
// seconds, the cost left, the speed of finished runs), so that it reads the indexes and not
// every row with its spec and result.json: 1.1 s at 10^5 runs without them.
constexpr std::string_view kV11 = R"sql(
CREATE INDEX runs_summary ON runs(run_id, state, cost, wall_seconds);
CREATE INDEX results_speed ON results(run_id, particle_steps_per_second);
)sql";

// Version 12: each attempt keeps what made it (contract/build_record.h, as JSON: wetsim's
// version, commit, build type, compiler and flags, the pair kernel that ran and the host), as
// the worker reported it in result.json or progress.json; NULL where it did not (attempts
// before this version, workers of older builds, a session that died before reporting).
constexpr std::string_view kV12 = R"sql(
ALTER TABLE attempts ADD COLUMN build TEXT;
)sql";

constexpr std::array kMigrations = {kV1, kV2, kV3, kV4, kV5, kV6, kV7, kV8, kV9, kV10, kV11, kV12};
static_assert(kMigrations.size() == kSchemaVersion,
              "kSchemaVersion and the list of migrations disagree");

}  // namespace

const std::vector<std::string_view>& migrations() {
  static const std::vector<std::string_view> all(kMigrations.begin(), kMigrations.end());
  return all;
}

int user_version(const Db& db) {
  Statement st(db, "PRAGMA user_version");
  if (!st.step()) db.fail("PRAGMA user_version returned nothing");
  return static_cast<int>(st.column_int64(0));
}

void migrate(Db& db, int target) {
  if (target > static_cast<int>(migrations().size())) {
    throw StoreError(fmt::format("{}: no migration to schema version {}", db.path(), target));
  }
  for (int k = user_version(db) + 1; k <= target; ++k) {
    // The version is read again under the write lock: another process may have migrated
    // between our first read and our BEGIN, and a step must never run twice.
    db.exec("BEGIN IMMEDIATE");
    try {
      if (user_version(db) < k) {
        db.exec(migrations()[static_cast<std::size_t>(k - 1)]);
        db.exec(fmt::format("PRAGMA user_version = {}", k));
      }
      db.exec("COMMIT");
    } catch (const StoreError& e) {
      db.rollback_quietly();
      throw StoreError(fmt::format("{} (migrating to schema version {})", e.what(), k));
    }
  }
}

}  // namespace wetstore
