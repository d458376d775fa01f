// What the store's tests share: a raw second connection to the file, a fresh store path per
// test, and records to put in.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <optional>
#include <string>

#include "run_store.h"

namespace wetstore::testing {

namespace fs = std::filesystem;

// A second, raw connection: what another process (or the sqlite3 shell) sees in the file.
class Raw {
 public:
  explicit Raw(const std::string& path) {
    if (sqlite3_open(path.c_str(), &db_) != SQLITE_OK) ADD_FAILURE() << sqlite3_errmsg(db_);
  }
  ~Raw() { sqlite3_close(db_); }
  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << (err ? err : "");
    }
    sqlite3_free(err);
  }
  // The first column of the first row, as text ("" if none).
  std::string text(const std::string& sql) {
    sqlite3_stmt* st = nullptr;
    std::string out;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &st, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << sql << ": " << sqlite3_errmsg(db_);
    } else if (sqlite3_step(st) == SQLITE_ROW && sqlite3_column_text(st, 0)) {
      out = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
    }
    sqlite3_finalize(st);
    return out;
  }

 private:
  sqlite3* db_ = nullptr;
};

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wetstore_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "store.sqlite").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::string path_;
};

inline RunRecord make_run(const std::string& id, double cost, const std::string& point = "{}",
                          double phi = 0.7) {
  RunRecord r;
  r.run_id = id;
  r.spec_json = R"({"id":")" + id + R"("})";
  r.point_json = point;
  r.state_point = {phi, 0.01, 18};
  r.cost = cost;
  return r;
}

// A run as a program of schema 1 to 5 wrote it, with the runs.dir that version 6 dropped
// (Store::insert_run writes the current layout only).
inline std::string old_run_insert(const std::string& id, const std::string& point) {
  return "INSERT INTO runs (run_id, spec, dir, point, phi, epsilon, L, cost, state) VALUES ('" +
         id + "', '{\"id\":\"" + id + "\"}', '/old/place/runs/" + id + "', '" + point +
         "', 0.7, 0.01, 18, 10, 'pending')";
}

// A result as the stores before schema 8 kept it (results.status "done"), and the run's
// state as store_result set it: today's store_result writes schema 8's outcome column.
inline void old_store_result(Raw& raw, const std::string& id, double fs, std::int64_t step,
                             double wall, double finished) {
  raw.exec("INSERT INTO results (run_id, status, Fs, Fs_low, Fs_high, result_json) VALUES ('" +
           id + "', 'done', " + std::to_string(fs) + ", " + std::to_string(fs - 0.0005) + ", " +
           std::to_string(fs + 0.0005) + R"(, '{"status":"done"}'))");
  raw.exec("UPDATE runs SET state = 'done', last_checkpoint_step = " + std::to_string(step) +
           ", wall_seconds = " + std::to_string(wall) + ", finished_at = " +
           std::to_string(finished) + " WHERE run_id = '" + id + "'");
}

inline RunResult make_result(const std::string& id, std::optional<double> fs,
                             std::optional<double> ff = std::nullopt) {
  RunResult r;
  r.run_id = id;
  r.outcome = "fluid";
  if (fs) r.F_s = CriticalValue{*fs, *fs - 0.0005, *fs + 0.0005};
  if (ff) r.F_f = CriticalValue{*ff, *ff - 0.0005, *ff + 0.0005};
  r.particle_steps_per_second = 1.5e7;
  r.result_json = R"({"format":2,"status":"done","outcome":"fluid"})";
  return r;
}

// "d" + std::to_string(i) trips GCC 12's -Wrestrict false positive at -O3; appending does not.
inline std::string numbered(std::string prefix, int i) { return prefix.append(std::to_string(i)); }

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace wetstore::testing
