// What made a run's session: the build of wetsim (version, git commit, build type, compiler and
// its flags), the pair kernel it actually ran (with the SIMD lanes the CPU gave the full-list
// kernel) and the host. Written by wetsim into result.json and progress.json, kept per attempt
// by the store, shown by `wetsim inspect`, `wetsweep history`, `results --runs-table` and the
// report: a result can say what built it, and a study that mixes builds is told so.
#pragma once

#include <optional>
#include <string>

#include "contract/document_fields.h"

namespace wetcontract {

struct BuildRecord {
  using is_document = void;
  static constexpr const char* kDescription =
      "What made this session: wetsim's build, the pair kernel it ran and the host.";
  std::string version, commit, build_type, compiler, flags;
  std::string pair_kernel;  // half, full-avx512, full-avx2 or full-scalar: what ran
  std::string host;
  template <class V, class Self>
  static void fields(V& v, Self& s) {
    v("version", s.version, "wetsim's version.");
    v("commit", s.commit,
      "The git commit it was built from (\"-dirty\" with uncommitted changes), or why none.");
    v("build_type", s.build_type, "CMake's build type (Release, Debug, ...).");
    v("compiler", s.compiler, "The C++ compiler and its version.");
    v("flags", s.flags, "The compiler flags that shape the code (optimisation, -march).");
    v("pair_kernel", s.pair_kernel,
      "The pair loop that ran: half, or full with the lanes this CPU gave it (full-avx512, "
      "full-avx2, full-scalar; all three give the same bits).");
    v("host", s.host, "The host name of the machine the session ran on.");
  }
  // The build alone (not the kernel or host): two sessions of one build share it.
  std::string build_label() const {
    return "wetsim " + version + " " + commit + " (" + build_type + ", " + compiler + ", " +
           flags + ")";
  }
  // The whole record in one line, for inspect, history and the report.
  std::string describe() const {
    return build_label() + ", pair kernel " + pair_kernel + ", host " + host;
  }
};

// What a document's optional record says, or that it has none.
inline std::string describe_build(const std::optional<BuildRecord>& b) {
  return b ? b->describe() : "not recorded (written by a build before builds were recorded)";
}

}  // namespace wetcontract
