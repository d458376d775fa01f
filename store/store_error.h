// The store's one error type, in its own header so that the store's lower parts (sqlite_db.h)
// need not include the facade (run_store.h) that is built on them.
#pragma once

#include <stdexcept>

namespace wetstore {

class StoreError : public std::runtime_error {  // message names the database file and why
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wetstore
