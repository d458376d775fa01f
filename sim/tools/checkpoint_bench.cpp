#include "tools/checkpoint_bench.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "io/h5_run_file.h"

namespace wetsim {
namespace {

namespace fs = std::filesystem;

// Rows as a run writes them between two checkpoints: snapshots of every disk, the series
// samples in between. The values do not matter to the cost, only their number.
OutputBuffer checkpoint_rows(int disks, int frames, std::int64_t first_step) {
  OutputBuffer b;
  for (int k = 0; k < frames; ++k) {
    SnapshotFrame f;
    f.step = first_step + k;
    f.time = double(f.step);
    f.position.assign(2 * disks, 0.5 + k);
    f.velocity.assign(2 * disks, 0.25);
    f.image.assign(2 * disks, 0);
    for (int i = 0; i + 1 < disks; i += 2) f.bridges.insert(f.bridges.end(), {i, i + 1});
    b.snapshots.push_back(std::move(f));
    for (int j = 0; j < 20; ++j) b.series.push_back(SeriesRow{});
  }
  return b;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int checkpoint_bench(const CheckpointBenchOptions& opt) {
  const std::string path = (fs::path(opt.dir) / "checkpoint_bench.h5").string();
  RunFileHeader h;
  h.L = 24;
  h.radius.assign(opt.disks, 0.5);
  h.species.assign(opt.disks, 0);
  h.bin_centres.assign(12, 1.0);
  h.spec_json = "{}";
  h5_create_run_file(path, h);
  RowCounts counts;
  std::int64_t step = 0;
  const OutputBuffer one = checkpoint_rows(opt.disks, opt.frames_per_checkpoint, 0);
  const double frame_bytes = opt.disks * 2 * (8 + 8 + 8) + opt.disks * 4.0;
  std::cout << fmt::format(
      "checkpoint write of {} snapshots of {} disks ({:.2f} MB) to run.h5; median of {} "
      "(seconds)\n{:>12} {:>10} {:>16} {:>14} {:>8}\n",
      opt.frames_per_checkpoint, opt.disks, opt.frames_per_checkpoint * frame_bytes / 1e6,
      opt.repeats, "run.h5 MB", "frames", "in place (now)", "copy (before)", "ratio");
  using Clock = std::chrono::steady_clock;
  for (double mb : opt.sizes_mb) {
    // Grow the file to the size in large in-place batches (not timed).
    while (double(fs::file_size(path)) < mb * 1e6) {
      counts = h5_append(path, checkpoint_rows(opt.disks, 200, step), counts);
      step += 200;
    }
    std::vector<double> in_place, by_copy;
    for (int r = 0; r < opt.repeats; ++r) {  // taking turns, so drift hits both alike
      for (AppendWay way : {AppendWay::kInPlace, AppendWay::kByCopy}) {
        const auto t0 = Clock::now();
        counts = h5_append(path, one, counts, way);
        const double s = std::chrono::duration<double>(Clock::now() - t0).count();
        (way == AppendWay::kInPlace ? in_place : by_copy).push_back(s);
      }
    }
    const double a = median(in_place), b = median(by_copy);
    std::cout << fmt::format("{:>12.0f} {:>10} {:>16.4f} {:>14.4f} {:>8.1f}\n",
                             double(fs::file_size(path)) / 1e6, counts.snapshots, a, b, b / a);
  }
  fs::remove(path);
  return 0;
}

}  // namespace wetsim
