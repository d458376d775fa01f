#include "sqlite_db.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <cstring>

namespace wetstore {
namespace {

// The operating system's reason when the file system failed SQLite, as " (reason)": "disk
// I/O error" alone does not say that the disk is full or read-only.
std::string os_reason(sqlite3* db) {
  const int primary = sqlite3_extended_errcode(db) & 0xff;
  const int os = sqlite3_system_errno(db);
  const bool file_system = primary == SQLITE_IOERR || primary == SQLITE_FULL ||
                           primary == SQLITE_CANTOPEN || primary == SQLITE_READONLY;
  return file_system && os != 0 ? fmt::format(" ({})", std::strerror(os)) : "";
}

std::string reason(sqlite3* db) { return sqlite3_errmsg(db) + os_reason(db); }

}  // namespace

Db::Db(std::string path) : path_(std::move(path)) {
  const int rc =
      sqlite3_open_v2(path_.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (rc != SQLITE_OK) {
    // sqlite3_open_v2 hands back a handle even on failure (except out of memory); it holds
    // the message and must still be closed.
    const std::string msg = db_ ? reason(db_) : sqlite3_errstr(rc);
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw StoreError(fmt::format("{}: cannot open the database: {}", path_, msg));
  }
  // Extended codes tell SQLITE_IOERR_FSYNC from a plain SQLITE_IOERR in messages.
  sqlite3_extended_result_codes(db_, 1);
}

Db::~Db() { sqlite3_close_v2(db_); }

void Db::exec(std::string_view sql) {
  const std::string text(sql);
  char* err = nullptr;
  if (sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err + os_reason(db_) : reason(db_);
    sqlite3_free(err);
    throw StoreError(fmt::format("{}: {}: {}", path_, text, msg));
  }
}

std::int64_t Db::changes() const { return sqlite3_changes64(db_); }

bool Db::autocommit() const { return sqlite3_get_autocommit(db_) != 0; }

void Db::rollback_quietly() noexcept {
  // Some failures (SQLITE_FULL, SQLITE_IOERR, ...) roll back by themselves; a second ROLLBACK
  // would only fail with "no transaction is active".
  if (!autocommit()) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
}

void Db::fail(std::string_view what) const {
  throw StoreError(fmt::format("{}: {}: {}", path_, what, reason(db_)));
}

Statement::Statement(const Db& db, std::string_view sql) : db_(db), sql_(sql) {
  if (sqlite3_prepare_v2(db_.handle(), sql_.data(), static_cast<int>(sql_.size()), &stmt_,
                         nullptr) != SQLITE_OK) {
    db_.fail(fmt::format("cannot prepare \"{}\"", sql_));
  }
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

namespace {

void check_bind(const Db& db, int rc, int index, const std::string& sql) {
  if (rc != SQLITE_OK) db.fail(fmt::format("cannot bind parameter {} of \"{}\"", index, sql));
}

}  // namespace

Statement& Statement::bind(int index, double value) {
  check_bind(db_, sqlite3_bind_double(stmt_, index, value), index, sql_);
  return *this;
}

Statement& Statement::bind(int index, std::int64_t value) {
  check_bind(db_, sqlite3_bind_int64(stmt_, index, value), index, sql_);
  return *this;
}

Statement& Statement::bind(int index, std::string_view value) {
  // SQLITE_TRANSIENT: SQLite copies the text, so the caller's string may die before step().
  check_bind(
      db_,
      sqlite3_bind_text64(stmt_, index, value.data(), value.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
      index, sql_);
  return *this;
}

Statement& Statement::bind(int index, std::nullopt_t) {
  check_bind(db_, sqlite3_bind_null(stmt_, index), index, sql_);
  return *this;
}

Statement& Statement::bind(int first, const StatePoint& p) {
  return bind(first, p.phi).bind(first + 1, p.epsilon).bind(first + 2, p.L);
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  db_.fail(fmt::format("\"{}\" failed", sql_));
}

void Statement::run() {
  if (step()) throw StoreError(fmt::format("{}: \"{}\" returned rows", db_.path(), sql_));
}

void Statement::reset() {
  sqlite3_reset(stmt_);  // its code repeats the last step's, already reported there
  sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

double Statement::column_double(int column) const { return sqlite3_column_double(stmt_, column); }

std::int64_t Statement::column_int64(int column) const {
  return sqlite3_column_int64(stmt_, column);
}

std::string Statement::column_text(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, column));
  // Ask for the size after the text: sqlite3_column_text may convert the value first.
  const int size = sqlite3_column_bytes(stmt_, column);
  return text ? std::string(text, static_cast<std::size_t>(size)) : std::string();
}

std::optional<double> Statement::column_optional_double(int column) const {
  if (is_null(column)) return std::nullopt;
  return column_double(column);
}

StatePoint Statement::column_state_point(int first) const {
  return {column_double(first), column_double(first + 1), column_double(first + 2)};
}

}  // namespace wetstore
