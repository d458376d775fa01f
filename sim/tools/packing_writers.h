// The formats `wetsim export` writes a run's snapshots in, one writer each, fed one frame at a
// time (a long run is streamed, never held whole). Every number is written with 17 significant
// digits, so that a reader gets back the doubles of run.h5 exactly. The packing is 2D; the
// formats are 3D: z = 0, vz = 0, and a thin box in z (`thickness`, a disk's largest
// diameter), open in z.
//  - extended XYZ (OVITO, ASE): one file, a frame per block; the box as Lattice with pbc="T T F".
//    ASE takes the species column for chemical symbols: small disks are H, large He, and the
//    disk_type column names them (small, large).
//  - LAMMPS dump (MDAnalysis, OVITO): one file, `ITEM: ATOMS id type x y z vx vy vz radius`,
//    ids and types from 1 as LAMMPS counts them (disk id + 1, species + 1).
//  - VTK XML (ParaView): a .vtu per frame and a .pvd time series; disks as points (vertex
//    cells) with radius, velocity, species and id, capillary bridges as line cells.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "state/output_rows.h"

namespace wetsim {

struct PackingRun {
  double L = 0;          // the square box's edge
  double thickness = 0;  // of the box in z
  std::vector<double> radius;
  std::vector<std::int32_t> species;  // 0 small, 1 large
  std::vector<std::int32_t> ids;      // row k of a frame is disk ids[k]
};

struct PackingFrame {
  std::int64_t index = 0;  // in run.h5
  double F_e = 0;          // the body force's amplitude at the frame's time
  const SnapshotFrame* data = nullptr;
};

class PackingWriter {
 public:
  virtual ~PackingWriter() = default;
  virtual void frame(const PackingFrame& f) = 0;
  virtual void finish() = 0;  // flushes and closes; throws naming the file if it cannot
};

// A text file that names itself when it cannot be written (a full disk): what each writer
// writes through.
class CheckedTextFile {
 public:
  explicit CheckedTextFile(std::filesystem::path path);
  void write(const std::string& text);
  void close();  // throws std::runtime_error naming the file if anything failed

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

// Into `folder` (made by the caller): packing.xyz, packing.dump, packing.pvd + packing/*.vtu.
std::unique_ptr<PackingWriter> make_xyz_writer(const std::filesystem::path& folder,
                                               const PackingRun& run);
std::unique_ptr<PackingWriter> make_lammps_writer(const std::filesystem::path& folder,
                                                  const PackingRun& run);
std::unique_ptr<PackingWriter> make_vtk_writer(const std::filesystem::path& folder,
                                               const PackingRun& run);

// The species' names, for the formats that carry them ("small", "large").
const char* species_name(std::int32_t code);

}  // namespace wetsim
