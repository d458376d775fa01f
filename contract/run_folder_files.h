// The files of a run folder: who writes each, who reads it. wetsim writes everything but
// request.json, worker.log and wetsim.sbatch; the driver writes those and reads the rest, never
// writing a file wetsim owns. docs/architecture.md ("The worker contract") tells their life.
#pragma once

#include <array>

namespace wetcontract {

// The driver's request: the canonical spec it registered (wetsim run request.json --out DIR).
inline constexpr const char* kRequestFile = "request.json";
// wetsim's copy of the spec it runs, written first; a resume reads it back.
inline constexpr const char* kSpecFile = "spec.json";
// Advisory progress (step, time, speed, ETA), refreshed every few seconds; never read back
// by wetsim.
inline constexpr const char* kProgressFile = "progress.json";
// Written last, atomically: its presence means the run ended (done or failed).
inline constexpr const char* kResultFile = "result.json";
// Time series, steps, profiles and snapshots (H5MD); rewritten via run.h5.tmp.
inline constexpr const char* kRunFile = "run.h5";
inline constexpr const char* kRunFileTmp = "run.h5.tmp";
// The newest checkpoint, the one before it, and the one being written (renamed into place).
inline constexpr const char* kCheckpointFile = "checkpoint.bin";
inline constexpr const char* kPreviousCheckpointFile = "checkpoint.prev.bin";
inline constexpr const char* kNewCheckpointFile = "checkpoint.new.bin";
// The state just before a final fixed step's verdict, for a longer run (--continue-from).
inline constexpr const char* kContinuationFile = "continuation.bin";
// wetsim's lock on the folder (a flock, held while it runs; the file names the holder).
inline constexpr const char* kWorkerLockFile = "wetsim.lock";
// wetsim's stdout and stderr, captured by the driver (on Slurm: by sbatch --output).
inline constexpr const char* kWorkerLog = "worker.log";
// On Slurm: the run's batch script, written by the driver; `sbatch wetsim.sbatch` in the
// folder runs (or resumes) the run by hand.
inline constexpr const char* kSlurmScriptFile = "wetsim.sbatch";

// The shared folder of prepared packings, beside the run folders (the driver passes
// --prepared-dir <runs>/prepared to protocol-I and II runs): <preparation hash><suffix> holds
// one packing at the end of its preparation, written by the first run that prepared it and
// read by every later run of the same preparation (the trials of one seed).
inline constexpr const char* kPreparedFolder = "prepared";
inline constexpr const char* kPreparedSuffix = ".prepared.bin";

// Every file that may hold a checkpoint, newest first.
inline constexpr std::array<const char*, 3> kCheckpointFiles = {kCheckpointFile, kNewCheckpointFile,
                                                                kPreviousCheckpointFile};

}  // namespace wetcontract
