// Backing off from a batch system that refuses: sbatch turned away for a per-user or QOS limit,
// a full controller or one that does not answer, or squeue that cannot read the queue. The
// driver waits before it asks again, twice as long after each refusal in a row (from
// backoff_first_seconds up to backoff_max_seconds), and fails nothing meanwhile. The back-off
// lives in the store (its settings), not in the driver: a Slurm driver makes one pass after
// another, `sync` from cron is a new process each time, and `status` says why runs wait.
#pragma once

#include <optional>
#include <string>

#include "run_store.h"

namespace wetsweep {

// What a back-off is from: submitting (sbatch) or reading the queue (squeue, scontrol).
enum class BackoffFrom { kSubmit, kQueue };

struct Backoff {
  std::string reason;  // what the batch system said, as the driver last saw it
  double since = 0;    // the first refusal in a row (unix seconds)
  int refusals = 0;    // in a row
  double next_try = 0;  // not before (unix seconds)
};

std::optional<Backoff> read_backoff(const wetstore::Store& store, BackoffFrom from);
// Whether the driver must not ask yet.
bool backing_off(const wetstore::Store& store, BackoffFrom from, double now);
// One refusal more: the next try after min(first * 2^(refusals - 1), max) seconds.
Backoff note_refusal(wetstore::Store& store, BackoffFrom from, const std::string& reason,
                     double now, double first_seconds, double max_seconds);
void clear_backoff(wetstore::Store& store, BackoffFrom from);

// Runs held back by the batch system's limits (not a refusal: the driver did not ask), as
// the last pass saw them ("" when none was).
std::string read_held(const wetstore::Store& store);
void note_held(wetstore::Store& store, const std::string& why);

// The lines `status` prints for them: "Slurm refused submissions 3 times since 07:40:12:
// <reason>; next try at 07:44:12" (empty when there is nothing to say).
std::string describe_waits(const wetstore::Store& store, double now);

}  // namespace wetsweep
