// How a study's runs are submitted to Slurm: the study's "slurm" block. Every value ends up on
// an #SBATCH line of a run's batch script (driver/slurm_batch.h), so each is checked for its
// form here and a line break or a stray option cannot get in.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace wetsweep {

// Packed allocations ("slurm": {"pack": {...}}): instead of one array task per run, the driver
// submits allocations of `nodes` nodes with `cpus` CPUs each, and a pilot on each node
// (`wetsweep pilot`) runs ready runs back to back on its CPUs until none is left, none fits
// the time left, or the allocation ends (driver/pack_pool.h).
struct SlurmPack {
  int cpus = 0;                // 0: no packing, one task per run
  int nodes = 1;               // per allocation, a pilot on each
  int allocations = 1;         // at most this many queued or running at once
  int idle_seconds = 60;       // a pilot with nothing to do waits this long for more work
  bool start_late = false;     // start a run that will not end before the warning (it
                               // checkpoints at the signal), instead of leaving it
};
inline constexpr int kPackCpusMax = 4096, kPackNodesMax = 1024, kPackAllocationsMax = 1000;

struct SlurmOptions {
  std::string partition, account, qos;    // empty: the cluster's defaults
  std::string time_limit = "1-00:00:00";  // sbatch --time, per allocation ("time")
  int signal_seconds = 300;               // checkpoint this long before the time limit
  std::string memory;                     // sbatch --mem; empty: the cluster's default
  int throttle = 100;                     // at most this many of the study's tasks at once (%K)
  std::vector<std::string> extra;         // further sbatch options, each "--name[=value]"
  SlurmPack pack;
};

// The forms the reader checks (std::regex, ECMAScript) and the schema states (JSON Schema
// "pattern", also ECMAScript), defined once. A name: nothing that could end the #SBATCH line.
inline constexpr const char* kSlurmNamePattern = R"(^[A-Za-z0-9_.+-]{1,64}$)";
// M, M:S, H:M:S, D-H, D-H:M, D-H:M:S; at most 6 digits a field, so no sum can overflow.
inline constexpr const char* kSlurmTimePattern =
    R"(^(?:(\d{1,6})-)?(\d{1,6})(?::(\d{1,6}))?(?::(\d{1,6}))?$)";
inline constexpr const char* kSlurmMemoryPattern = R"(^[1-9][0-9]{0,9}[KMGT]?$)";
inline constexpr const char* kSbatchOptionPattern = R"(^--[a-z][a-z0-9-]*(=[^\s'"\\]+)?$)";
inline constexpr int kSignalSecondsMin = 10, kSignalSecondsMax = 65535;  // Slurm's limit
inline constexpr int kThrottleMax = 100000;

// The "slurm" block of study `file`; throws StudyError naming slurm.KEY and the reason.
SlurmOptions read_slurm_options(const nlohmann::json& block, const std::string& file);

// Slurm's time formats: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S, in seconds (-1 if not one).
long long slurm_time_seconds(const std::string& t);

}  // namespace wetsweep
