// How a study's runs are submitted to Slurm: the study's "slurm" block. Every value ends up on
// an #SBATCH line of a run's batch script (driver/slurm_batch.h), so each is checked for its
// form here and a line break or a stray option cannot get in.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace wetsweep {

struct SlurmOptions {
  std::string partition, account, qos;    // empty: the cluster's defaults
  std::string time_limit = "1-00:00:00";  // sbatch --time, per allocation ("time")
  int signal_seconds = 300;               // checkpoint this long before the time limit
  std::string memory;                     // sbatch --mem; empty: the cluster's default
  int throttle = 100;                     // at most this many of the study's tasks at once (%K)
  std::vector<std::string> extra;         // further sbatch options, each "--name[=value]"
};

// The "slurm" block of study `file`; throws StudyError naming slurm.KEY and the reason.
SlurmOptions read_slurm_options(const nlohmann::json& block, const std::string& file);

// Slurm's time formats: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S, in seconds (-1 if not one).
long long slurm_time_seconds(const std::string& t);

}  // namespace wetsweep
