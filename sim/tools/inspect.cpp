#include "tools/inspect.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "contract/result_checksum.h"
#include "contract/result_document.h"
#include "contract/run_folder_files.h"
#include "io/checkpoint.h"
#include "io/file_util.h"
#include "io/h5_run_file.h"
#include "spec/spec_json.h"

namespace wetsim {
namespace {

namespace fs = std::filesystem;
using namespace wetcontract;  // the run folder's file names

bool show_checkpoint(const std::string& path) {
  try {
    const LoadedCheckpoint c = read_checkpoint(path, 0);
    const State& s = c.state;
    double ke = 0;
    for (std::size_t i = 0; i < s.size(); ++i) ke += 0.5 * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    std::cout << fmt::format(
        "{}: OK (checksum verified)\n  spec hash {:016x}, step {}, phase {}, disks {}, "
        "bridges {}\n  forcing step {} ({} finished), ruptures {}, rows in run.h5: series {}, "
        "steps {}, snapshots {}\n  wall seconds so far {:.1f}, sum v^2/2 {:.6g}\n",
        path, c.spec_hash, s.step, phase_names(s.phase).name, s.size(), c.bridges.size(), s.forcing_index,
        s.finished_steps.size(), s.ruptures, s.written.series, s.written.steps, s.written.snapshots,
        s.wall_seconds, ke);
    return true;
  } catch (const CheckpointError& e) {
    std::cout << e.what() << "\n";
    return false;
  }
}

bool show_h5(const std::string& path) {
  try {
    const RowCounts n = h5_verify(path);
    std::cout << fmt::format(
        "{}: OK (every value read back): {} series rows, {} steps, {} "
        "snapshots\n",
        path, n.series, n.steps, n.snapshots);
    return true;
  } catch (const std::exception& e) {
    std::cout << e.what() << "\n";
    return false;
  }
}

// result.json: its checksum (a file without one does not verify), its members, and that it is
// the result of the folder's spec.
bool show_result(const fs::path& file, const std::string& run_id) {
  try {
    const auto j = nlohmann::json::parse(read_text_file(file.string()));
    if (const std::string why = result_checksum_problem(j); !why.empty()) {
      std::cout << file.string() << ": " << why << "\n";
      return false;
    }
    const ResultDocument d = read_result(j, file.string());
    if (!run_id.empty() && d.spec_hash != run_id) {
      std::cout << fmt::format("{}: the result of run {}, not of this folder's run {}\n",
                               file.string(), d.spec_hash, run_id);
      return false;
    }
    std::cout << fmt::format("{}: OK (checksum verified): {}, outcome {}\n  made by: {}\n",
                             file.string(), d.status, describe_outcome(d),
                             describe_build(d.build));
    return true;
  } catch (const std::exception& e) {
    std::cout << file.string() << ": unreadable: " << e.what() << "\n";
    return false;
  }
}

}  // namespace

int inspect(const std::string& path, bool partial) {
  if (!fs::exists(path)) {
    std::cout << path << ": does not exist\n";
    return 4;
  }
  if (!fs::is_directory(path)) {
    const bool ok = path.ends_with(".h5") ? show_h5(path) : show_checkpoint(path);
    return ok ? 0 : 4;
  }
  bool ok = true;
  const fs::path d(path);
  // A complete run has its spec, its run file and its result; a run that has not ended (with
  // --partial) may lack any of them, but what it has must verify.
  std::string missing;
  for (const char* name : {kSpecFile, kRunFile, kResultFile}) {
    if (!fs::exists(d / name)) missing += (missing.empty() ? "" : ", ") + std::string(name);
  }
  if (!partial && !missing.empty()) {
    std::cout << fmt::format("{}: not a complete run folder: {} missing{}\n", path, missing,
                             fs::exists(d / kCheckpointFile)
                                 ? fmt::format(" (it has a checkpoint: wetsim run --resume {})", path)
                                 : "");
    ok = false;
  }
  std::string run_id;
  if (fs::exists(d / kSpecFile)) {
    try {
      const RunSpec spec = spec_from_file((d / kSpecFile).string());
      run_id = spec_hash_hex(spec);
      std::cout << fmt::format("{}: OK, run id {}\n", (d / kSpecFile).string(), run_id);
    } catch (const SpecError& e) {
      std::cout << e.what() << "\n";
      ok = false;
    }
  }
  for (const char* name : {kCheckpointFile, kPreviousCheckpointFile, kContinuationFile}) {
    if (fs::exists(d / name)) ok = show_checkpoint((d / name).string()) && ok;
  }
  if (fs::exists(d / kRunFile)) ok = show_h5((d / kRunFile).string()) && ok;
  if (fs::exists(d / kResultFile)) ok = show_result(d / kResultFile, run_id) && ok;
  return ok ? 0 : 4;
}

}  // namespace wetsim
