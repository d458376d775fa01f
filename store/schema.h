// The store's schema as an ordered list of migrations. Migration k (1-based) brings
// PRAGMA user_version from k-1 to k; a database is never edited by hand, only migrated, so
// any store of any age reaches the current layout by replaying the missing steps.
#pragma once

#include <string_view>
#include <vector>

#include "sqlite_db.h"

namespace wetstore {

// The SQL scripts, migrations()[k-1] being migration k. Its size is kSchemaVersion.
const std::vector<std::string_view>& migrations();

// PRAGMA user_version of the connection's database.
int user_version(const Db& db);

// Applies migrations user_version+1 .. target, each in its own BEGIN IMMEDIATE transaction
// that also sets user_version, so a crash between two leaves a valid older version. A
// database already at or past target is left alone (the caller refuses newer ones).
void migrate(Db& db, int target);

}  // namespace wetstore
