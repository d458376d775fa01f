// Runs a shell command for the command-line tests and returns its exit status and its
// stdout and stderr together.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace wetsim::testing {

struct Outcome {
  int rc = -1;
  std::string output;  // stdout and stderr
};

inline Outcome sh(const std::string& cmd) {
  Outcome o;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), buf.size(), p)) o.output += buf.data();
  const int status = p ? pclose(p) : -1;
  o.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

}  // namespace wetsim::testing
