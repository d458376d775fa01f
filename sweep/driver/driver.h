// The driver: registers a study's runs in the store, runs them on the local cores, ingests
// their results, and resumes whatever was left unfinished (docs/architecture.md, "The life of
// a run"; the loop itself is session.cpp). It is the only writer of the store; workers write
// only their run folders.
#pragma once

#include <optional>
#include <string>

#include "driver/driver_options.h"

namespace wetsweep {

// Exit codes: 0 all runs done (slurm with detach: submitted); 1 some runs failed; 2 bad study
// or input; 75 interrupted (resume with `wetsweep resume`); 4 store, I/O or batch-system error.
int launch(const std::string& study_file, const DriverOptions& opt);
int resume(const std::optional<std::string>& study, const DriverOptions& opt);
// One pass over the studies that run on Slurm (or the one named): book the jobs that ended,
// ingest their results, advance the plans, submit what is ready. 0, or 1 if runs failed.
int sync(const std::optional<std::string>& study, const DriverOptions& opt);

}  // namespace wetsweep
