// Runs: inserting, linking to studies, listing and the state transitions the driver makes.
#include <fmt/format.h>

#include "run_store.h"
#include "store_impl.h"

namespace wetstore {
namespace {

// Every run, with the point it was registered with. read_run expects these columns in this
// order; a clause added after it names the runs table r.
constexpr std::string_view kAllRuns =
    "SELECT r.run_id, r.spec, r.point, r.phi, r.epsilon, r.L, r.cost, r.state, r.attempts, "
    "r.last_checkpoint_step, r.host, r.pid, r.started_at, r.finished_at, r.wall_seconds, "
    "r.exit_code, r.error, r.job, r.threads, r.final_stage_duration, r.seed FROM runs r";

// The runs of study ?1, in the columns of kAllRuns; each carries that study's point (schema
// v4), not the one it was registered with, which a run shared by two studies got from
// whichever registered it first.
constexpr std::string_view kRunsOfStudy =
    "SELECT r.run_id, r.spec, COALESCE(s.point, r.point), r.phi, r.epsilon, r.L, r.cost, "
    "r.state, r.attempts, r.last_checkpoint_step, r.host, r.pid, r.started_at, r.finished_at, "
    "r.wall_seconds, r.exit_code, r.error, r.job, r.threads, r.final_stage_duration, r.seed FROM runs r "
    "JOIN study_runs s ON s.run_id = r.run_id AND s.study_id = ?1";

RunRecord read_run(const Statement& st) {
  RunRecord r;
  r.run_id = st.column_text(0);
  r.spec_json = st.column_text(1);
  r.point_json = st.column_text(2);
  r.state_point = st.column_state_point(3);
  r.cost = st.column_double(6);
  r.state = run_state_from(st.column_text(7));
  r.attempts = static_cast<int>(st.column_int64(8));
  r.last_checkpoint_step = st.column_int64(9);
  r.host = st.column_text(10);
  r.pid = st.column_int64(11);  // NULL (no worker) reads as 0
  r.started_at = st.column_double(12);
  r.finished_at = st.column_double(13);
  r.wall_seconds = st.column_double(14);
  r.exit_code = st.column_int64(15);
  r.error = st.column_text(16);
  r.job = st.column_text(17);
  r.threads = static_cast<int>(st.column_int64(18));
  r.final_stage_duration = st.column_double(19);
  r.seed = st.column_int64(20);
  return r;
}

// 0 means "none" for a pid or a time stamp; the column holds NULL then, which is what the
// sqlite3 shell and a later query (pid IS NULL) understand.
std::optional<std::int64_t> unless_zero(std::int64_t v) {
  return v != 0 ? std::optional(v) : std::nullopt;
}
std::optional<double> unless_zero(double v) { return v != 0 ? std::optional(v) : std::nullopt; }

void expect_one_row(const Db& db, const std::string& run_id) {
  if (db.changes() != 1) {
    throw StoreError(fmt::format("{}: no run {} in the store", db.path(), run_id));
  }
}

}  // namespace

bool Store::insert_run(const RunRecord& r) {
  bool inserted = false;
  transaction([&] {
    Statement st(impl_->db,
                 "INSERT OR IGNORE INTO runs (run_id, spec, point, phi, epsilon, L, cost, state, "
                 "attempts, last_checkpoint_step, host, pid, started_at, finished_at, "
                 "wall_seconds, exit_code, error, job, threads, final_stage_duration, seed) "
                 "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, "
                 "?16, ?17, ?18, ?19, ?20, ?21)");
    st.bind_all(r.run_id, r.spec_json, r.point_json, r.state_point, r.cost, to_string(r.state),
                r.attempts, r.last_checkpoint_step, r.host, unless_zero(r.pid),
                unless_zero(r.started_at), unless_zero(r.finished_at), r.wall_seconds, r.exit_code,
                r.error, r.job, r.threads, r.final_stage_duration, r.seed)
        .run();
    inserted = impl_->db.changes() == 1;
  });
  return inserted;
}

void Store::link_run(std::int64_t study, const std::string& run_id,
                     const std::optional<std::string>& point) {
  transaction([&] {
    if (schema_version() < 4) {  // a store held at an older version (migration tests)
      Statement old(impl_->db,
                    "INSERT OR IGNORE INTO study_runs (study_id, run_id) VALUES (?1, ?2)");
      old.bind_all(study, run_id).run();
      return;
    }
    // The conflict clause covers only the primary key: a study or run that does not exist
    // still fails on its foreign key.
    Statement st(impl_->db,
                 "INSERT INTO study_runs (study_id, run_id, point) VALUES (?1, ?2, "
                 "COALESCE(?3, (SELECT point FROM runs WHERE run_id = ?2))) "
                 "ON CONFLICT (study_id, run_id) DO UPDATE SET point = "
                 "COALESCE(?3, study_runs.point)");
    st.bind(1, study).bind(2, run_id).bind(3, point).run();
  });
}

void Store::unlink_all_runs(std::int64_t study) {
  transaction([&] {
    Statement st(impl_->db, "DELETE FROM study_runs WHERE study_id = ?1");
    st.bind_all(study).run();
  });
}

std::optional<RunRecord> Store::run(const std::string& run_id) const {
  Statement st(impl_->db, fmt::format("{} WHERE r.run_id = ?1", kAllRuns));
  st.bind(1, run_id);
  if (!st.step()) return std::nullopt;
  return read_run(st);
}

std::vector<RunRecord> Store::runs(std::optional<std::int64_t> study,
                                   std::optional<RunState> state) const {
  std::string sql(study ? kRunsOfStudy : kAllRuns);
  if (state) {
    // Runs in one state first (the index on state), then their link: without CROSS JOIN
    // SQLite walks all the study's links and reads every run's row, spec and all, to test its
    // state (1 s at 10^5 runs for the few that run).
    if (study) sql.replace(sql.find(" JOIN study_runs"), 5, " CROSS JOIN");
    sql += " WHERE r.state = ?2";
  }
  // run_id breaks ties so that the order, and with it the schedule, is reproducible.
  sql += " ORDER BY r.cost DESC, r.run_id ASC";
  Statement st(impl_->db, sql);
  if (study) st.bind(1, *study);
  if (state) st.bind(2, to_string(*state));
  std::vector<RunRecord> out;
  while (st.step()) out.push_back(read_run(st));
  return out;
}

std::map<RunState, int> Store::counts(std::optional<std::int64_t> study) const {
  std::map<RunState, int> out;
  for (RunState s : {RunState::kPending, RunState::kRunning, RunState::kInterrupted,
                     RunState::kDone, RunState::kFailed}) {
    out[s] = 0;
  }
  std::string sql = "SELECT r.state, COUNT(*) FROM runs r";
  if (study) sql += " JOIN study_runs s ON s.run_id = r.run_id AND s.study_id = ?1";
  sql += " GROUP BY r.state";
  Statement st(impl_->db, sql);
  if (study) st.bind(1, *study);
  while (st.step()) out[run_state_from(st.column_text(0))] = static_cast<int>(st.column_int64(1));
  return out;
}

std::map<RunState, double> Store::costs(std::int64_t study) const {
  std::map<RunState, double> out;
  Statement st(impl_->db,
               "SELECT r.state, COALESCE(SUM(r.cost), 0) FROM runs r JOIN study_runs s "
               "ON s.run_id = r.run_id AND s.study_id = ?1 GROUP BY r.state");
  st.bind(1, study);
  while (st.step()) out[run_state_from(st.column_text(0))] = st.column_double(1);
  return out;
}

Store::Totals Store::totals(std::int64_t study) const {
  Statement st(impl_->db,
               "SELECT COALESCE(SUM(r.wall_seconds), 0), "
               "COALESCE(SUM(CASE WHEN r.state = 'pending' THEN r.cost ELSE 0 END), 0) "
               "FROM runs r JOIN study_runs s ON s.run_id = r.run_id AND s.study_id = ?1");
  st.bind(1, study);
  st.step();
  return {st.column_double(0), st.column_double(1)};
}

Store::Throughput Store::throughput(std::optional<std::int64_t> study) const {
  std::string sql =
      "SELECT COALESCE(SUM(x.particle_steps_per_second * r.wall_seconds), 0), "
      "COALESCE(SUM(r.wall_seconds), 0), COUNT(*) FROM results x JOIN runs r ON r.run_id = x.run_id "
      "WHERE r.state = 'done' AND r.wall_seconds > 0 AND x.particle_steps_per_second > 0";
  if (study) sql += " AND r.run_id IN (SELECT run_id FROM study_runs WHERE study_id = ?1)";
  Statement st(impl_->db, sql);
  if (study) st.bind(1, *study);
  st.step();
  return {st.column_double(0), st.column_double(1), static_cast<int>(st.column_int64(2))};
}

void Store::mark_running(const std::string& run_id, const std::string& host, std::int64_t pid,
                         double started_at, const std::string& job) {
  transaction([&] {
    // error and finished_at stay: they tell why and when the previous attempt ended. The job
    // stays after the run ends too: it names the allocation whose log tells the rest.
    Statement st(impl_->db,
                 "UPDATE runs SET state = ?5, attempts = attempts + 1, host = ?2, "
                 "pid = ?3, started_at = ?4, job = ?6 WHERE run_id = ?1");
    st.bind_all(run_id, host, unless_zero(pid), started_at, to_string(RunState::kRunning), job)
        .run();
    expect_one_row(impl_->db, run_id);
    Statement rec(impl_->db,
                  "INSERT OR REPLACE INTO attempts (run_id, attempt, backend, host, pid, job, "
                  "started_at) SELECT ?1, attempts, ?2, ?3, ?4, ?5, ?6 FROM runs WHERE run_id = ?1");
    rec.bind_all(run_id, job.empty() ? "local" : "slurm", host, unless_zero(pid), job, started_at)
        .run();
  });
}

void Store::place_attempt(const std::string& run_id, const std::string& host,
                          const std::string& job) {
  transaction([&] {
    Statement st(impl_->db,
                 "UPDATE attempts SET host = ?2, job = ?3 WHERE run_id = ?1 AND attempt = "
                 "(SELECT attempts FROM runs WHERE run_id = ?1)");
    st.bind_all(run_id, host, job).run();
  });
}

void Store::record_attempt_build(const std::string& run_id, const std::string& build_json) {
  transaction([&] {
    Statement st(impl_->db,
                 "UPDATE attempts SET build = ?2 WHERE run_id = ?1 AND attempt = "
                 "(SELECT attempts FROM runs WHERE run_id = ?1)");
    st.bind_all(run_id, build_json).run();
  });
}

void close_attempt(const Db& db, const std::string& run_id, RunState state,
                   const std::string& reason, std::int64_t exit_code, std::int64_t step,
                   double ended_at) {
  Statement st(db,
               "UPDATE attempts SET ended_at = ?2, end_state = ?3, exit_code = ?4, reason = ?5, "
               "step = ?6 WHERE run_id = ?1 AND ended_at IS NULL AND attempt = "
               "(SELECT attempts FROM runs WHERE run_id = ?1)");
  st.bind_all(run_id, ended_at > 0 ? ended_at : unix_now(),
              to_string(state), exit_code, reason, step)
      .run();
}

std::vector<Attempt> Store::attempts(const std::string& run_id) const {
  Statement st(impl_->db,
               "SELECT attempt, backend, host, pid, job, started_at, ended_at, end_state, "
               "exit_code, reason, step, COALESCE(build, '') FROM attempts WHERE run_id = ?1 "
               "ORDER BY attempt");
  st.bind(1, run_id);
  std::vector<Attempt> out;
  while (st.step()) {
    Attempt a;
    a.attempt = static_cast<int>(st.column_int64(0));
    a.backend = st.column_text(1);
    a.host = st.column_text(2);
    a.pid = st.column_int64(3);
    a.job = st.column_text(4);
    a.started_at = st.column_double(5);
    a.ended_at = st.column_double(6);
    a.end_state = st.column_text(7);
    a.exit_code = st.column_int64(8);
    a.reason = st.column_text(9);
    a.step = st.column_int64(10);
    a.build = st.column_text(11);
    out.push_back(a);
  }
  return out;
}

void Store::mark_state(const std::string& run_id, RunState state, const std::string& error,
                       std::int64_t exit_code, std::int64_t last_checkpoint_step,
                       double wall_seconds, double finished_at) {
  if (state == RunState::kRunning) {
    // Running needs a host, a pid and an attempt counted: only mark_running records those.
    throw StoreError(
        fmt::format("{}: run {}: use mark_running to mark a run running", path_, run_id));
  }
  transaction([&] {
    Statement st(impl_->db,
                 "UPDATE runs SET state = ?2, pid = NULL, error = ?3, exit_code = ?4, "
                 "last_checkpoint_step = ?5, wall_seconds = ?6, finished_at = ?7 "
                 "WHERE run_id = ?1");
    st.bind_all(run_id, to_string(state), error, exit_code, last_checkpoint_step, wall_seconds,
                unless_zero(finished_at))
        .run();
    expect_one_row(impl_->db, run_id);
    close_attempt(impl_->db, run_id, state, error, exit_code, last_checkpoint_step, finished_at);
  });
}

}  // namespace wetstore
