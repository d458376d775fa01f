#include "tools/export_command.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "contract/exit_codes.h"
#include "contract/run_folder_files.h"
#include "io/h5_run_file.h"
#include "tools/frame_selection.h"
#include "tools/packing_writers.h"
#include "tools/series_command.h"

namespace wetsim {
namespace {

namespace fs = std::filesystem;
using namespace wetcontract;

// The body force's amplitude at time t: that of the forcing step whose span holds t (the last
// one begun, between steps), from run.h5's steps table.
double force_at(const RunTable& steps, double t) {
  const auto col = [&](const char* name) -> const std::vector<double>* {
    for (std::size_t c = 0; c < steps.names.size(); ++c)
      if (steps.names[c] == name) return &steps.columns[c];
    return nullptr;
  };
  const auto *start = col("t_start"), *force = col("F_e");
  if (!start || !force) return 0;
  double F = force->empty() ? 0 : force->front();
  for (std::size_t r = 0; r < start->size(); ++r) {
    if ((*start)[r] <= t) F = (*force)[r];
  }
  return F;
}

// Removes a folder unless released (the export failed half way).
struct FolderGuard {
  fs::path path;
  bool keep = false;
  ~FolderGuard() {
    std::error_code ec;
    if (!keep) fs::remove_all(path, ec);
  }
};

// MDAnalysis's LAMMPS reader takes no time from the dump: its ts.time is the frame's index
// times the Universe's dt. Where the exported frames are evenly spaced in time, the dt that makes
// ts.time tau is that spacing; say it (and where they are not, what to read instead).
std::string mdanalysis_time_hint(const std::vector<double>& times,
                                 const std::vector<std::int64_t>& frames) {
  if (frames.size() < 2) return "";
  const double first = times[static_cast<std::size_t>(frames[0])];
  const double spacing = times[static_cast<std::size_t>(frames[1])] - first;
  bool even = spacing > 0;
  for (std::size_t k = 2; k < frames.size() && even; ++k) {
    const double t = times[static_cast<std::size_t>(frames[k])];
    even = std::fabs(t - (first + static_cast<double>(k) * spacing)) <= 1e-9 * std::fabs(t);
  }
  return even ? fmt::format("wetsim export: MDAnalysis: Universe(\"packing.dump\", "
                            "format=\"LAMMPSDUMP\", dt={:.17g}) gives ts.time in tau from {:.17g} "
                            "(add that to ts.time); ts.data[\"step\"] is the integration step\n",
                            spacing, first)
              : "wetsim export: MDAnalysis: the frames are not evenly spaced in time, so no dt makes "
                "ts.time tau; the times are packing.xyz's Time and run.h5's "
                "particles/all/position/time\n";
}

}  // namespace

int export_run(const ExportOptions& o, std::ostream& log) {
  const fs::path file = fs::is_directory(o.run) ? fs::path(o.run) / kRunFile : fs::path(o.run);
  const fs::path run_dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  if (!fs::exists(file)) {
    log << fmt::format("wetsim export: {}: no such file (a run folder holds run.h5)\n",
                       file.string());
    return kExitBadInput;
  }
  std::set<std::string> formats;
  for (const std::string& f : o.formats) {
    if (std::find(kExportFormats.begin(), kExportFormats.end(), f) == kExportFormats.end()) {
      log << fmt::format("wetsim export: --format {}: unknown (allowed: xyz, lammps, vtk, csv, "
                         "all)\n",
                         f);
      return kExitBadInput;
    }
    if (f == "all") {
      formats.insert({"xyz", "lammps", "vtk"});
    } else if (f != "csv") {  // series.csv comes with every export
      formats.insert(f);
    }
  }
  const fs::path out = o.out.empty() ? run_dir / "export" : fs::path(o.out);
  const fs::path tmp = out.string() + fmt::format(".tmp-{}", ::getpid());
  try {
    const SnapshotReader reader(file.string());
    std::vector<std::int64_t> frames;
    try {
      frames = o.time_range.empty() ? select_frames(o.frames, reader.frames())
                                    : select_times(o.time_range, reader.times());
    } catch (const std::invalid_argument& e) {
      log << fmt::format("wetsim export: {}: {}\n", file.string(), e.what());
      return kExitBadInput;
    }
    PackingRun run;
    run.L = reader.header().L;
    run.radius = reader.header().radius;
    run.species = reader.header().species;
    run.ids = reader.ids();
    run.thickness = 2 * *std::max_element(run.radius.begin(), run.radius.end());
    const RunTable steps = h5_read_table(file.string(), true);
    FolderGuard guard{tmp};
    fs::remove_all(tmp);
    fs::create_directories(tmp);
    std::vector<std::unique_ptr<PackingWriter>> writers;
    if (formats.contains("xyz")) writers.push_back(make_xyz_writer(tmp, run));
    if (formats.contains("lammps")) writers.push_back(make_lammps_writer(tmp, run));
    if (formats.contains("vtk")) writers.push_back(make_vtk_writer(tmp, run));
    for (const std::int64_t i : frames) {  // one frame in memory at a time
      const SnapshotFrame s = reader.frame(i);
      const PackingFrame f{i, force_at(steps, s.time), &s};
      for (auto& w : writers) w->frame(f);
    }
    for (auto& w : writers) w->finish();
    {
      std::ofstream csv(tmp / "series.csv");
      if (print_series(file.string(), false, csv) != kExitOk) {
        throw std::runtime_error((tmp / "series.csv").string() + ": cannot write the time series");
      }
    }
    // Into place: an older export of the same name goes only once the new one is whole.
    const fs::path old = out.string() + fmt::format(".old-{}", ::getpid());
    if (fs::exists(out)) fs::rename(out, old);
    fs::rename(tmp, out);
    guard.keep = true;
    fs::remove_all(old);
    log << fmt::format("wetsim export: {} frame(s) of {} into {}: {}series.csv\n", frames.size(),
                       file.string(), out.string(),
                       fmt::format("{}{}{}", formats.contains("xyz") ? "packing.xyz, " : "",
                                   formats.contains("lammps") ? "packing.dump, " : "",
                                   formats.contains("vtk") ? "packing.pvd (packing/*.vtu), " : ""));
    if (formats.contains("lammps")) log << mdanalysis_time_hint(reader.times(), frames);
    return kExitOk;
  } catch (const std::exception& e) {
    log << fmt::format("wetsim export: {}\n", e.what());
    return kExitIo;
  }
}

}  // namespace wetsim
