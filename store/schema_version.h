// The store's schema version (SQLite user_version): the number of migrations in schema.cpp,
// which checks that the two agree. Its own header so that both the facade (run_store.h) and
// the migrations below it read it.
#pragma once

namespace wetstore {

inline constexpr int kSchemaVersion = 12;

}  // namespace wetstore
