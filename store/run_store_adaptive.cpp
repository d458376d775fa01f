// The adaptive measurements' tables (schema v3): bisection chains with their trials, and
// fluidization branches with the snapshot each started from.
#include <fmt/format.h>

#include "run_store.h"
#include "store_impl.h"

namespace wetstore {

BisectionChain read_chain(const Statement& st) {
  BisectionChain c;
  c.chain = st.column_text(0);
  c.point_json = st.column_text(1);
  c.seed = st.column_int64(2);
  c.state_point = st.column_state_point(3);
  c.trials_per_round = static_cast<int>(st.column_int64(6));
  c.tolerance = st.column_double(7);
  c.low = st.column_double(8);
  c.high = st.column_double(9);
  c.state = chain_state_from(st.column_text(10));
  c.rounds = static_cast<int>(st.column_int64(11));
  c.note = st.column_text(12);
  return c;
}

void Store::upsert_chain(std::int64_t study, const BisectionChain& c) {
  transaction([&] {
    Statement st(impl_->db,
                 "INSERT OR REPLACE INTO bisection_chains (study_id, chain, point, seed, phi, "
                 "epsilon, L, trials_per_round, tolerance, low, high, state, rounds, note) "
                 "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14)");
    st.bind_all(study, c.chain, c.point_json, c.seed, c.state_point, c.trials_per_round,
                c.tolerance, c.low, c.high, to_string(c.state), c.rounds, c.note)
        .run();
  });
}

std::vector<BisectionChain> Store::chains(std::int64_t study) const {
  Statement st(impl_->db, fmt::format("SELECT {} FROM bisection_chains WHERE study_id = ?1 "
                                      "ORDER BY point, seed, chain",
                                      kChainColumns));
  st.bind(1, study);
  std::vector<BisectionChain> out;
  while (st.step()) out.push_back(read_chain(st));
  return out;
}

void Store::add_trial(std::int64_t study, const std::string& chain, const BisectionTrial& t) {
  transaction([&] {
    Statement st(impl_->db,
                 "INSERT OR IGNORE INTO bisection_trials (study_id, chain, run_id, F_e, round, "
                 "extension) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    st.bind_all(study, chain, t.run_id, t.F_e, t.round, t.extension).run();
  });
}

std::vector<BisectionTrial> Store::trials(std::int64_t study, const std::string& chain) const {
  Statement st(impl_->db,
               "SELECT run_id, F_e, round, extension FROM bisection_trials WHERE study_id = ?1 "
               "AND chain = ?2 ORDER BY round, F_e, extension");
  st.bind(1, study).bind(2, chain);
  std::vector<BisectionTrial> out;
  while (st.step()) {
    out.push_back({st.column_text(0), st.column_double(1), static_cast<int>(st.column_int64(2)),
                   static_cast<int>(st.column_int64(3))});
  }
  return out;
}

void Store::add_continuation(const Continuation& c) {
  transaction([&] {
    Statement st(impl_->db,
                 "INSERT OR IGNORE INTO continuations (run_id, source_run_id, extension) "
                 "VALUES (?1, ?2, ?3)");
    st.bind_all(c.run_id, c.source_run_id, c.extension).run();
  });
}

std::optional<Continuation> Store::continuation(const std::string& run_id) const {
  Statement st(impl_->db,
               "SELECT run_id, source_run_id, extension FROM continuations WHERE run_id = ?1");
  st.bind(1, run_id);
  if (!st.step()) return std::nullopt;
  return Continuation{st.column_text(0), st.column_text(1), static_cast<int>(st.column_int64(2))};
}

void Store::add_branch(const Branch& b) {
  transaction([&] {
    Statement st(impl_->db,
                 "INSERT OR IGNORE INTO branches (run_id, parent_run_id, snapshot_file, "
                 "snapshot_frame, branch) VALUES (?1, ?2, ?3, ?4, ?5)");
    st.bind_all(b.run_id, b.parent_run_id, b.snapshot_file, b.snapshot_frame, b.branch).run();
  });
}

namespace {
constexpr const char* kBranchColumns =
    "SELECT run_id, parent_run_id, snapshot_file, snapshot_frame, branch FROM branches ";
Branch read_branch(const Statement& st) {
  return {st.column_text(0), st.column_text(1), st.column_text(2), st.column_int64(3),
          static_cast<int>(st.column_int64(4))};
}
}  // namespace

std::vector<Branch> Store::branches_of(const std::string& parent_run_id) const {
  Statement st(impl_->db,
               std::string(kBranchColumns) + "WHERE parent_run_id = ?1 ORDER BY branch, run_id");
  st.bind(1, parent_run_id);
  std::vector<Branch> out;
  while (st.step()) out.push_back(read_branch(st));
  return out;
}

std::map<std::string, Branch> Store::branches_in(std::int64_t study) const {
  Statement st(impl_->db, std::string(kBranchColumns) +
                              "WHERE run_id IN (SELECT run_id FROM study_runs WHERE study_id = ?1)");
  st.bind(1, study);
  std::map<std::string, Branch> out;
  while (st.step()) {
    Branch b = read_branch(st);
    out.emplace(b.run_id, std::move(b));
  }
  return out;
}

std::map<std::string, Continuation> Store::continuations_in(std::int64_t study) const {
  Statement st(impl_->db,
               "SELECT run_id, source_run_id, extension FROM continuations WHERE run_id IN "
               "(SELECT run_id FROM study_runs WHERE study_id = ?1)");
  st.bind(1, study);
  std::map<std::string, Continuation> out;
  while (st.step()) {
    out.emplace(st.column_text(0), Continuation{st.column_text(0), st.column_text(1),
                                                static_cast<int>(st.column_int64(2))});
  }
  return out;
}

std::optional<Branch> Store::branch(const std::string& run_id) const {
  Statement st(impl_->db, std::string(kBranchColumns) + "WHERE run_id = ?1");
  st.bind(1, run_id);
  if (!st.step()) return std::nullopt;
  return read_branch(st);
}

}  // namespace wetstore
