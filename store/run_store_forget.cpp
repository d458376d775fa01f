// Forgetting a study: its links, chains, trials and point summaries go, and with them the runs
// that no other study has and that no remaining run starts from (a branch's parent, an
// extended trial's source), with their results. One transaction: a crash leaves the study
// whole or gone.
#include <set>

#include "run_store.h"
#include "store_impl.h"

namespace wetstore {
namespace {

std::set<std::string> column(const Db& db, const std::string& sql, std::int64_t study) {
  Statement st(db, sql);
  if (sql.find("?1") != std::string::npos) st.bind(1, study);
  std::set<std::string> out;
  while (st.step()) out.insert(st.column_text(0));
  return out;
}

// (run, the run it starts from) for branches and continuations.
std::vector<std::pair<std::string, std::string>> starts_from(const Db& db) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const char* sql : {"SELECT run_id, parent_run_id FROM branches",
                          "SELECT run_id, source_run_id FROM continuations"}) {
    Statement st(db, sql);
    while (st.step()) out.emplace_back(st.column_text(0), st.column_text(1));
  }
  return out;
}

}  // namespace

std::vector<std::string> Store::forget_study(std::int64_t study) {
  std::vector<std::string> removed;
  transaction([&] {
    const Db& db = impl_->db;
    std::set<std::string> gone = column(db, "SELECT run_id FROM study_runs WHERE study_id = ?1", study);
    for (const std::string& kept :
         column(db, "SELECT run_id FROM study_runs WHERE study_id != ?1", study))
      gone.erase(kept);
    // A run that stays keeps what it starts from, and so on up the chain.
    const auto edges = starts_from(db);
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& [run, source] : edges) {
        if (!gone.count(run) && gone.erase(source) > 0) changed = true;
      }
    }
    for (const char* sql :
         {"DELETE FROM bisection_trials WHERE study_id = ?1",
          "DELETE FROM bisection_chains WHERE study_id = ?1",
          "DELETE FROM state_points WHERE study_id = ?1", "DELETE FROM study_runs WHERE study_id = ?1"}) {
      Statement(db, sql).bind(1, study).run();
    }
    // The rows that refer to a run first, all of them, then the runs (foreign keys).
    for (const char* sql :
         {"DELETE FROM results WHERE run_id = ?1", "DELETE FROM attempts WHERE run_id = ?1",
          "DELETE FROM branches WHERE run_id = ?1",
          "DELETE FROM continuations WHERE run_id = ?1", "DELETE FROM runs WHERE run_id = ?1"}) {
      for (const std::string& id : gone) Statement(db, sql).bind(1, id).run();
    }
    Statement(db, "DELETE FROM studies WHERE id = ?1").bind(1, study).run();
    removed.assign(gone.begin(), gone.end());
  });
  return removed;
}

}  // namespace wetstore
