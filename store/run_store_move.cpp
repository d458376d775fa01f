// Moving studies between stores (wetsweep archive and restore): a snapshot of some studies'
// rows as a store file of its own, and the import of such a file into another store.
//
// The snapshot is taken in one read transaction on the source (not the backup API): the
// store is in WAL mode, so a reader sees the database as it was at its first read for as long
// as the transaction lasts, while a driver goes on committing beside it, and only the rows of
// the chosen studies are copied (the backup API copies every page of every study, and
// restarts while a writer changes the source).
#include <fmt/format.h>

#include <filesystem>
#include <set>

#include "run_store.h"
#include "store_impl.h"

namespace wetstore {
namespace {

// The runs of the studies in temp.move_studies, closed over what they start from (a branch's
// parent, a continuation's source), since those rows must come along for the foreign keys.
constexpr std::string_view kMoveRuns = R"sql(
CREATE TEMP TABLE move_runs AS
WITH RECURSIVE needed(run_id) AS (
  SELECT run_id FROM main.study_runs WHERE study_id IN (SELECT id FROM temp.move_studies)
  UNION
  SELECT run_id FROM main.bisection_trials WHERE study_id IN (SELECT id FROM temp.move_studies)
  UNION
  SELECT c.source_run_id FROM main.continuations c JOIN needed n ON c.run_id = n.run_id
  UNION
  SELECT b.parent_run_id FROM main.branches b JOIN needed n ON b.run_id = n.run_id
)
SELECT run_id FROM needed;
)sql";

// Rows copied as they are, table by table, children after their parents. state_points is
// derived (refresh_points) and settings belong to the source store, so neither moves.
constexpr std::string_view kCopyRows = R"sql(
INSERT INTO snap.studies SELECT * FROM main.studies WHERE id IN (SELECT id FROM temp.move_studies);
INSERT INTO snap.runs SELECT * FROM main.runs WHERE run_id IN (SELECT run_id FROM temp.move_runs);
INSERT INTO snap.study_runs SELECT * FROM main.study_runs
  WHERE study_id IN (SELECT id FROM temp.move_studies);
INSERT INTO snap.results SELECT * FROM main.results
  WHERE run_id IN (SELECT run_id FROM temp.move_runs);
INSERT INTO snap.attempts SELECT * FROM main.attempts
  WHERE run_id IN (SELECT run_id FROM temp.move_runs);
INSERT INTO snap.continuations SELECT * FROM main.continuations
  WHERE run_id IN (SELECT run_id FROM temp.move_runs);
INSERT INTO snap.branches SELECT * FROM main.branches
  WHERE run_id IN (SELECT run_id FROM temp.move_runs);
INSERT INTO snap.bisection_chains SELECT * FROM main.bisection_chains
  WHERE study_id IN (SELECT id FROM temp.move_studies);
INSERT INTO snap.bisection_trials SELECT * FROM main.bisection_trials
  WHERE study_id IN (SELECT id FROM temp.move_studies);
)sql";

// Another database attached to the store's connection for the life of this object (as `snap`
// or `src`); at the end, whatever happened, the temporary tables of this file dropped and the
// database detached. Outside a transaction both ways: SQLite attaches and detaches only there.
class Attached {
 public:
  Attached(Db& db, const std::string& path, const char* name) : db_(db), name_(name) {
    Statement(db_, fmt::format("ATTACH DATABASE ?1 AS {}", name_)).bind(1, path).run();
  }
  ~Attached() {
    try {
      db_.exec(
          "DROP TABLE IF EXISTS temp.move_runs; DROP TABLE IF EXISTS temp.move_studies; "
          "DROP TABLE IF EXISTS temp.import_runs; DROP TABLE IF EXISTS temp.import_map;");
      db_.exec(fmt::format("DETACH DATABASE {}", name_));
    } catch (...) {  // a cleanup: the connection closes with the store at the latest
    }
  }
  Attached(const Attached&) = delete;
  Attached& operator=(const Attached&) = delete;

 private:
  Db& db_;
  const char* name_;
};

// The snapshot's studies against this store's: same name, same definition (merged) or
// another definition (a conflict); each in temp.import_map with its id here (NULL: new).
void map_studies(Db& db) {
  db.exec(R"sql(
DROP TABLE IF EXISTS temp.import_map;
CREATE TEMP TABLE import_map AS
  SELECT s.id AS src_id, s.name AS name, m.id AS dst_id,
         (m.id IS NOT NULL AND m.definition != s.definition) AS differs
  FROM src.studies s LEFT JOIN main.studies m ON m.name = s.name;
)sql");
}

// What stands in the way of importing the attached snapshot (as src): studies of the same name
// with another definition, runs at another stage, chains at another stage; each by name.
std::vector<std::string> problems_attached(Db& db) {
  std::vector<std::string> problems;
  map_studies(db);
  Statement studies(db, "SELECT name FROM temp.import_map WHERE differs ORDER BY name");
  while (studies.step())
    problems.push_back(fmt::format("study '{}' is in the target store with another definition",
                                   studies.column_text(0)));
  // A run both have must be the same run, as far as the store tells: same state and, if
  // done, the same result.json (the files are compared by the caller).
  Statement runs(db, R"sql(
SELECT s.run_id, s.state, m.state FROM src.runs s JOIN main.runs m ON m.run_id = s.run_id
WHERE s.state != m.state
   OR (SELECT result_json FROM src.results WHERE run_id = s.run_id) IS NOT
    (SELECT result_json FROM main.results WHERE run_id = s.run_id)
ORDER BY s.run_id)sql");
  while (runs.step())
    problems.push_back(fmt::format(
        "run {} is in the target store as {} with another state or result (the archive's: {})",
        runs.column_text(0), runs.column_text(2), runs.column_text(1)));
  Statement chains(db, R"sql(
SELECT m.name, s.chain FROM src.bisection_chains s JOIN temp.import_map m ON m.src_id = s.study_id
JOIN main.bisection_chains d ON d.study_id = m.dst_id AND d.chain = s.chain
WHERE (s.point, s.seed, s.phi, s.epsilon, s.L, s.trials_per_round, s.tolerance, s.low, s.high,
     s.state, s.rounds, s.note) IS NOT
    (d.point, d.seed, d.phi, d.epsilon, d.L, d.trials_per_round, d.tolerance, d.low, d.high,
     d.state, d.rounds, d.note)
ORDER BY m.name, s.chain)sql");
  while (chains.step())
    problems.push_back(fmt::format("study '{}': chain {} is in the target store at another stage",
                                   chains.column_text(0), chains.column_text(1)));
  return problems;
}

}  // namespace

void Store::snapshot_studies(const std::vector<std::string>& names, const std::string& path) const {
  if (std::filesystem::exists(path))
    throw StoreError(fmt::format("{}: the snapshot file exists already", path));
  std::vector<std::int64_t> ids;
  for (const std::string& n : names) {
    const auto id = study_id(n);
    if (!id) throw StoreError(fmt::format("{}: no study named '{}'", path_, n));
    ids.push_back(*id);
  }
  // An empty store of this schema: the same migrations give the same columns in the same
  // order, so that rows copy with SELECT *.
  Store::open(path);
  Db& db = impl_->db;
  {
    const Attached snap(db, path, "snap");
    db.exec("BEGIN");  // deferred: a read snapshot of main from its first read on
    try {
      db.exec("CREATE TEMP TABLE move_studies(id INTEGER PRIMARY KEY)");
      for (std::int64_t id : ids)
        Statement(db, "INSERT INTO temp.move_studies VALUES (?1)").bind(1, id).run();
      db.exec(kMoveRuns);
      db.exec(kCopyRows);
      db.exec("COMMIT");
    } catch (...) {
      db.rollback_quietly();
      throw;
    }
  }
  // One self-contained file: the copy's WAL folded in and the journal mode a plain file's.
  Db snap(path);
  snap.exec("PRAGMA journal_mode = DELETE");
}

std::vector<std::string> Store::import_problems(const std::string& snapshot) const {
  const Attached src(impl_->db, snapshot, "src");
  return problems_attached(impl_->db);
}

std::vector<std::string> Store::snapshot_runs_known(const std::string& snapshot) const {
  std::vector<std::string> known;
  const Attached src(impl_->db, snapshot, "src");
  Statement st(impl_->db,
               "SELECT run_id FROM src.runs WHERE run_id IN (SELECT run_id FROM main.runs)");
  while (st.step()) known.push_back(st.column_text(0));
  return known;
}

Store::ImportSummary Store::import_studies(const std::string& snapshot, const std::string& note,
                                           const std::optional<std::string>& runs_folder,
                                           const std::function<void(const ImportSummary&)>& then) {
  ImportSummary summary;
  Db& db = impl_->db;
  const Attached src(db, snapshot, "src");
  transaction([&] {
    const std::vector<std::string> problems = problems_attached(db);
    if (!problems.empty()) throw StoreError(fmt::format("{}: {}", path_, problems.front()));
    if (runs_folder) set_runs_folder(*runs_folder);  // before the runs: an empty store's choice
    const double now = unix_now();
    // New studies get an id here; merged ones keep theirs.
    Statement(db, R"sql(
INSERT INTO main.studies (name, definition, created_at, updated_at, backend, backend_options)
SELECT s.name, s.definition, s.created_at, ?1, s.backend, s.backend_options
FROM src.studies s JOIN temp.import_map m ON m.src_id = s.id WHERE m.dst_id IS NULL)sql")
        .bind(1, now)
        .run();
    summary.studies_added = static_cast<int>(db.changes());
    db.exec(R"sql(
UPDATE temp.import_map SET dst_id = (SELECT id FROM main.studies WHERE name = import_map.name)
WHERE dst_id IS NULL;
CREATE TEMP TABLE import_runs AS
  SELECT run_id, state FROM src.runs WHERE run_id NOT IN (SELECT run_id FROM main.runs);
)sql");
    {
      Statement st(db, "SELECT count(*) FROM src.runs");
      st.step();
      summary.runs_skipped = static_cast<int>(st.column_int64(0));
    }
    // A run that was running where the archive was made runs nowhere here: it comes in as
    // interrupted (its checkpoint travelled with it), its worker's pid and job dropped,
    // its open attempt closed with the reason.
    db.exec(R"sql(
INSERT INTO main.runs SELECT * FROM src.runs WHERE run_id IN (SELECT run_id FROM temp.import_runs);
UPDATE main.runs SET state = 'interrupted', pid = NULL, job = NULL
  WHERE run_id IN (SELECT run_id FROM temp.import_runs WHERE state = 'running');
INSERT INTO main.results SELECT * FROM src.results
  WHERE run_id IN (SELECT run_id FROM temp.import_runs);
INSERT INTO main.attempts SELECT * FROM src.attempts
  WHERE run_id IN (SELECT run_id FROM temp.import_runs);
INSERT OR IGNORE INTO main.continuations SELECT * FROM src.continuations
  WHERE run_id IN (SELECT run_id FROM temp.import_runs);
INSERT OR IGNORE INTO main.branches SELECT * FROM src.branches
  WHERE run_id IN (SELECT run_id FROM temp.import_runs);
INSERT OR IGNORE INTO main.study_runs (study_id, run_id, point)
  SELECT m.dst_id, l.run_id, l.point FROM src.study_runs l JOIN temp.import_map m
  ON m.src_id = l.study_id;
INSERT OR IGNORE INTO main.bisection_chains
  SELECT m.dst_id, c.chain, c.point, c.seed, c.phi, c.epsilon, c.L, c.trials_per_round,
         c.tolerance, c.low, c.high, c.state, c.rounds, c.note
  FROM src.bisection_chains c JOIN temp.import_map m ON m.src_id = c.study_id;
INSERT OR IGNORE INTO main.bisection_trials
  SELECT m.dst_id, t.chain, t.run_id, t.F_e, t.round, t.extension
  FROM src.bisection_trials t JOIN temp.import_map m ON m.src_id = t.study_id;
)sql");
    Statement(db, R"sql(
UPDATE main.attempts SET ended_at = ?1, end_state = 'interrupted', reason = ?2
WHERE ended_at IS NULL
  AND run_id IN (SELECT run_id FROM temp.import_runs WHERE state = 'running'))sql")
        .bind_all(now, note)
        .run();
    Statement added(db, "SELECT run_id, state FROM temp.import_runs ORDER BY run_id");
    while (added.step()) {
      summary.runs_added.push_back(added.column_text(0));
      if (added.column_text(1) == "running")
        summary.runs_interrupted.push_back(added.column_text(0));
    }
    summary.runs_skipped -= static_cast<int>(summary.runs_added.size());
    Statement mapped(db, "SELECT dst_id FROM temp.import_map ORDER BY dst_id");
    while (mapped.step()) summary.studies.push_back(mapped.column_int64(0));
    for (std::int64_t study : summary.studies) refresh_points(study);
    if (then) then(summary);
  });
  return summary;
}

void Store::set_result_stamp(const std::string& run_id, const std::string& stamp) {
  transaction([&] {
    Statement(impl_->db, "UPDATE results SET files_stamp = ?2 WHERE run_id = ?1")
        .bind_all(run_id, stamp)
        .run();
  });
}

}  // namespace wetstore
