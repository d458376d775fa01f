// What the Store's source files share: the connection and the transaction depth. Not part of
// the interface (run_store.h); only store/*.cpp include it.
#pragma once

#include "run_store.h"
#include "sqlite_db.h"

namespace wetstore {

struct Store::Impl {
  explicit Impl(std::string path) : db(std::move(path)) {}
  Db db;
  // 0 outside transaction(); nested calls only count, so the outermost one commits.
  int depth = 0;
};

// The columns read_chain expects, in its order; bisection_chains is not aliased.
inline constexpr std::string_view kChainColumns =
    "chain, point, seed, phi, epsilon, L, trials_per_round, tolerance, low, high, state, rounds, "
    "note";
BisectionChain read_chain(const Statement& st);

// Unix seconds now, with the sub-second part: created_at and updated_at of studies.
double unix_now();

// Closes the run's open attempt record (schema 9) with the state booked at its end, the
// reason, the exit code and the checkpoint step; ended_at 0: now. No open record: nothing.
void close_attempt(const Db& db, const std::string& run_id, RunState state,
                   const std::string& reason, std::int64_t exit_code, std::int64_t step,
                   double ended_at);

}  // namespace wetstore
