// A fresh, empty folder for one test. The pid is in its name: ctest runs test cases in
// parallel, each in its own process, and two checkouts' suites may run on one machine at once,
// so a fixed name would let one test's files land in another's folder.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

namespace wetsim::testing {

inline std::string fresh_test_dir(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() /
                 (prefix + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d.string();
}

}  // namespace wetsim::testing
