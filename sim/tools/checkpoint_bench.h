// `wetsim bench checkpoint`: what one checkpoint's write to run.h5 costs as the file grows, for
// the in-place append (the scheme in use) and for the copy-append-rename it replaced, taking
// turns on the same file in the same run. Prints one row per file size.
#pragma once

#include <string>
#include <vector>

namespace wetsim {

struct CheckpointBenchOptions {
  std::vector<double> sizes_mb{10, 100, 1000};  // run.h5 sizes at which a checkpoint is timed
  int disks = 500;                              // about L = 24 at phi = 0.8
  int frames_per_checkpoint = 10;               // snapshots since the previous checkpoint
  int repeats = 3;                              // of each way at each size (the median is shown)
  std::string dir = ".";                        // where the scratch run.h5 is written
};

int checkpoint_bench(const CheckpointBenchOptions& opt);

}  // namespace wetsim
