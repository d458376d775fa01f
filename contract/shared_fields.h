// Descriptions of the members that more than one run-folder document carries (result.json and
// `spec --batch`'s answers both give the run id, the disks and the time step), written once so
// that the generated reference cannot describe one quantity two ways.
#pragma once

namespace wetcontract::shared_fields {

inline constexpr const char* kRunId = "The run id: the hash of the canonical spec, 16 hex digits.";
inline constexpr const char* kDisks = "Number of disks.";
inline constexpr const char* kTimeStep = "Time step (tau).";

}  // namespace wetcontract::shared_fields
