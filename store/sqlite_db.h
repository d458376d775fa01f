// A thin RAII layer over the SQLite C API: one connection (Db) and one prepared statement
// (Statement). Every failure becomes a StoreError whose message names the database file and
// carries sqlite3_errmsg, so a user reading it knows which file and what SQLite said.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "state_point.h"
#include "store_error.h"

struct sqlite3;
struct sqlite3_stmt;

namespace wetstore {

class Db {
 public:
  // Opens (creating if missing) the database at path, read-write.
  explicit Db(std::string path);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }

  // Runs one or more statements that return no rows of interest (DDL, BEGIN, PRAGMA x = y).
  void exec(std::string_view sql);
  // Rows changed by the latest INSERT, UPDATE or DELETE on this connection.
  std::int64_t changes() const;
  // True outside an explicit transaction (SQLite rolls some failures back by itself).
  bool autocommit() const;
  // ROLLBACK if a transaction is still open; for cleanup paths that are already throwing.
  void rollback_quietly() noexcept;

  // "<path>: <what>: <sqlite3_errmsg>": the message every failure carries.
  [[noreturn]] void fail(std::string_view what) const;

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(const Db& db, std::string_view sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are numbered from 1, as in SQLite. Doubles bind as REAL (bit-exact round
  // trip; note SQLite turns NaN into NULL), integers as INTEGER, strings as TEXT.
  Statement& bind(int index, double value);
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const std::string& value) {
    return bind(index, std::string_view(value));
  }
  Statement& bind(int index, const char* value) { return bind(index, std::string_view(value)); }
  Statement& bind(int index, std::nullopt_t);
  template <class T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind(index, std::nullopt);
  }
  // A state point takes three parameters, first .. first + 2, in the order phi, epsilon, L
  // that every table holding one uses: the one place where the three are matched to columns.
  Statement& bind(int first, const StatePoint& p);
  // Binds the arguments to parameters 1, 2, ... in order (a state point takes three).
  template <class... Args>
  Statement& bind_all(const Args&... args) {
    int index = 1;
    ((bind(index, args), index += parameters_of<Args>), ...);
    return *this;
  }

  // Advances to the next row: true if there is one, false when the statement is done.
  bool step();
  // Steps a statement that must not return rows (INSERT, UPDATE, DELETE) to completion.
  void run();
  // Makes the statement ready to run again with new bindings.
  void reset();

  // Columns are numbered from 0. NULL reads as 0 or "" (is_null tells them apart).
  bool is_null(int column) const;
  double column_double(int column) const;
  std::int64_t column_int64(int column) const;
  std::string column_text(int column) const;
  std::optional<double> column_optional_double(int column) const;
  // Columns first .. first + 2 as phi, epsilon, L (the counterpart of bind(first, StatePoint)).
  StatePoint column_state_point(int first) const;

 private:
  template <class T>
  static constexpr int parameters_of = std::is_same_v<T, StatePoint> ? 3 : 1;

  const Db& db_;
  std::string sql_;  // kept for error messages
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace wetstore
