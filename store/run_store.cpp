// Opening a store (refusals, pragmas, migrations), transactions, and studies. Runs live in
// run_store_runs.cpp, results and state points in run_store_results.cpp.
#include "run_store.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>

#include "schema.h"
#include "store_impl.h"

namespace wetstore {
namespace {

// The pragmas that make every commit durable and every write checked. Journal mode and
// foreign keys are read back: SQLite ignores a pragma it cannot honour rather than failing,
// and a store that silently fell back to a rollback journal or lost its foreign keys would
// be worse than no store.
void configure(Db& db) {
  {
    Statement st(db, "PRAGMA journal_mode = WAL");
    const std::string mode = st.step() ? st.column_text(0) : "";
    if (mode != "wal") {
      throw StoreError(fmt::format(
          "{}: cannot switch to WAL journal mode (SQLite answered \"{}\"); the store needs a "
          "local file system with shared-memory support",
          db.path(), mode));
    }
  }
  db.exec("PRAGMA synchronous = FULL");
  db.exec("PRAGMA foreign_keys = ON");
  Statement fk(db, "PRAGMA foreign_keys");
  if (!fk.step() || fk.column_int64(0) != 1) {
    throw StoreError(fmt::format("{}: this SQLite does not enforce foreign keys", db.path()));
  }
}

// Before SQLite opens (and so creates) the file.
void refuse_network_fs(const std::string& path) {
  std::string fs;
  if (on_network_file_system(path, &fs)) {
    throw StoreError(fmt::format(
        "{}: refusing a database on a network file system ({}): SQLite locking is unreliable "
        "there; put the store on a local disk (--db PATH)",
        path, fs));
  }
}

// Configures a freshly opened connection and brings its database to schema version target
// (kSchemaVersion but in tests).
void prepare(Db& db, int target) {
  const std::string& path = db.path();
  // First, so that reading the version and switching the journal mode wait up to 5 s for
  // another connection's lock instead of failing at once with SQLITE_BUSY.
  db.exec("PRAGMA busy_timeout = 5000");
  // The version is judged before anything is written: a database we refuse stays untouched,
  // journal mode included.
  const int found = user_version(db);
  if (found > kSchemaVersion) {
    throw StoreError(
        fmt::format("{}: schema version {} is newer than this program's ({}); use a newer wetsweep",
                    path, found, kSchemaVersion));
  }
  if (found > target) {
    throw StoreError(
        fmt::format("{}: schema version {} is past the version {} asked for", path, found, target));
  }
  configure(db);
  migrate(db, target);
  // A new store keeps its run folders in a folder of its own beside it, <store>.runs/ (it
  // follows the store when both move); one made before this says nothing, and its folders stay
  // beside it, where they are.
  if (found == 0 && target == kSchemaVersion)
    db.exec("INSERT OR IGNORE INTO settings (key, value) VALUES ('runs_layout', 'own_folder')");
}

}  // namespace

double unix_now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

std::unique_ptr<Store> Store::open(const std::string& path) {
  return create_at_version(path, kSchemaVersion);
}

std::unique_ptr<Store> Store::create_at_version(const std::string& path, int version) {
  if (version < 0 || version > kSchemaVersion) {
    throw StoreError(fmt::format("{}: no schema version {} (this program knows 0 to {})", path,
                                 version, kSchemaVersion));
  }
  refuse_network_fs(path);
  auto impl = std::make_unique<Impl>(path);
  prepare(impl->db, version);
  return std::unique_ptr<Store>(new Store(path, std::move(impl)));
}

Store::Store(std::string path, std::unique_ptr<Impl> impl)
    : path_(std::move(path)), impl_(std::move(impl)) {}

Store::~Store() = default;

int Store::schema_version() const { return user_version(impl_->db); }

void Store::transaction(const std::function<void()>& body) {
  // Nested calls join the outer transaction: a failure anywhere inside rolls back the whole
  // outermost body, which is what a caller composing writes expects. (A body that catches an
  // inner failure and carries on commits what the inner call wrote before it threw.)
  if (impl_->depth > 0) {
    body();
    return;
  }
  Db& db = impl_->db;
  // IMMEDIATE takes the write lock now, so a busy database shows up here (after the busy
  // timeout) and never halfway through the body.
  db.exec("BEGIN IMMEDIATE");
  impl_->depth = 1;
  try {
    body();
  } catch (...) {
    impl_->depth = 0;
    db.rollback_quietly();
    throw;
  }
  impl_->depth = 0;
  try {
    db.exec("COMMIT");
  } catch (...) {
    db.rollback_quietly();  // a failed COMMIT may leave the transaction open
    throw;
  }
}

std::int64_t Store::upsert_study(const std::string& name, const std::string& definition_json) {
  std::int64_t id = 0;
  transaction([&] {
    const double now = unix_now();
    // updated_at moves only when the definition changes: relaunching the same study is not
    // an edit.
    Statement up(impl_->db,
                 "INSERT INTO studies (name, definition, created_at, updated_at) "
                 "VALUES (?1, ?2, ?3, ?3) ON CONFLICT (name) DO UPDATE SET "
                 "definition = excluded.definition, updated_at = excluded.updated_at "
                 "WHERE definition IS NOT excluded.definition");
    up.bind_all(name, definition_json, now).run();
    id = *study_id(name);
  });
  return id;
}

std::optional<std::int64_t> Store::study_id(const std::string& name) const {
  Statement st(impl_->db, "SELECT id FROM studies WHERE name = ?1");
  st.bind(1, name);
  if (!st.step()) return std::nullopt;
  return st.column_int64(0);
}

std::vector<std::string> Store::study_names() const {
  Statement st(impl_->db, "SELECT name FROM studies ORDER BY name");
  std::vector<std::string> names;
  while (st.step()) names.push_back(st.column_text(0));
  return names;
}

std::string Store::study_definition(const std::string& name) const {
  Statement st(impl_->db, "SELECT definition FROM studies WHERE name = ?1");
  st.bind(1, name);
  if (!st.step()) throw StoreError(fmt::format("{}: no study named '{}'", path_, name));
  return st.column_text(0);
}

void Store::set_study_backend(std::int64_t study, const std::string& backend,
                              const std::string& options_json) {
  transaction([&] {
    Statement st(impl_->db, "UPDATE studies SET backend = ?2, backend_options = ?3 WHERE id = ?1");
    st.bind_all(study, backend, options_json).run();
    if (impl_->db.changes() != 1) {
      throw StoreError(fmt::format("{}: no study with id {}", path_, study));
    }
  });
}

std::pair<std::string, std::string> Store::study_backend(std::int64_t study) const {
  Statement st(impl_->db, "SELECT backend, backend_options FROM studies WHERE id = ?1");
  st.bind(1, study);
  if (!st.step()) throw StoreError(fmt::format("{}: no study with id {}", path_, study));
  return {st.column_text(0), st.column_text(1)};
}

std::string Store::runs_folder() const {
  Statement st(impl_->db, "SELECT value FROM settings WHERE key = 'runs_folder'");
  if (st.step()) return st.column_text(0);
  const std::filesystem::path store = std::filesystem::absolute(path_);
  if (setting("runs_layout") == std::optional<std::string>("own_folder"))
    return store.string() + kRunsFolderSuffix;
  return store.parent_path().string();  // a store from before <store>.runs/
}

void Store::set_runs_folder(const std::string& folder) {
  const std::string wanted = std::filesystem::absolute(folder).lexically_normal().string();
  transaction([&] {
    const std::string now = runs_folder();
    Statement st(impl_->db, "SELECT COUNT(*) FROM settings WHERE key = 'runs_folder'");
    st.step();
    const bool set = st.column_int64(0) > 0;
    Statement any(impl_->db, "SELECT COUNT(*) FROM runs");
    any.step();
    if ((set || any.column_int64(0) > 0) && std::filesystem::path(now).lexically_normal() !=
                                                std::filesystem::path(wanted).lexically_normal()) {
      throw StoreError(fmt::format(
          "{}: its run folders are in {}, not {} (a store keeps its run folders where they are)",
          path_, now, wanted));
    }
    Statement up(impl_->db,
                 "INSERT INTO settings (key, value) VALUES ('runs_folder', ?1) "
                 "ON CONFLICT (key) DO UPDATE SET value = excluded.value");
    up.bind(1, wanted).run();
  });
}

std::optional<std::string> Store::setting(const std::string& key) const {
  Statement st(impl_->db, "SELECT value FROM settings WHERE key = ?1");
  st.bind(1, key);
  if (st.step()) return st.column_text(0);
  return std::nullopt;
}

void Store::set_setting(const std::string& key, const std::string& value) {
  if (key == "runs_folder" || key == "runs_layout")
    throw StoreError(path_ + ": " + key + " is set by set_runs_folder or the store's creation");
  transaction([&] {
    Statement up(impl_->db,
                 "INSERT INTO settings (key, value) VALUES (?1, ?2) "
                 "ON CONFLICT (key) DO UPDATE SET value = excluded.value");
    up.bind(1, key).bind(2, value).run();
  });
}

void Store::erase_setting(const std::string& key) {
  if (key == "runs_folder" || key == "runs_layout")
    throw StoreError(path_ + ": " + key + " is set by set_runs_folder or the store's creation");
  transaction([&] {
    Statement del(impl_->db, "DELETE FROM settings WHERE key = ?1");
    del.bind(1, key).run();
  });
}

}  // namespace wetstore
