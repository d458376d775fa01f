#include <fmt/format.h>

#include <numbers>

#include "tools/packing_writers.h"

namespace wetsim {
namespace {

namespace fs = std::filesystem;

class XyzWriter final : public PackingWriter {
 public:
  XyzWriter(const fs::path& folder, const PackingRun& run)
      : run_(run), out_(folder / "packing.xyz") {}
  void frame(const PackingFrame& f) override {
    const SnapshotFrame& s = *f.data;
    const std::size_t n = run_.radius.size();
    // masses and momenta as well as velo: ASE's get_velocities() is momenta / masses, and
    // reads zeros from velo alone. The disks' mass is pi rho R^2 with rho = 1
    // (sim/model/disk_species.h). Time counts from the forcing's start, Step (H5MD's) from the
    // preparation's: both are said.
    std::string block = fmt::format(
        "{}\nLattice=\"{:.17g} 0 0 0 {:.17g} 0 0 0 {:.17g}\" "
        "Properties=species:S:1:pos:R:3:velo:R:3:masses:R:1:momenta:R:3:radius:R:1:disk_id:I:1:"
        "disk_type:S:1 pbc=\"T T F\" "
        "Time={:.17g} Step={} F_e={:.17g} frame={} time_from=forcing_start "
        "step_from=preparation_start\n",
        n, run_.L, run_.L, run_.thickness, s.time, s.step, f.F_e, f.index);
    for (std::size_t k = 0; k < n; ++k) {
      const std::int32_t id = run_.ids[k];
      const std::int32_t species = run_.species[static_cast<std::size_t>(id)];
      const double r = run_.radius[static_cast<std::size_t>(id)];
      const double m = std::numbers::pi * r * r;
      const double vx = s.velocity[2 * k], vy = s.velocity[2 * k + 1];
      block += fmt::format(
          "{} {:.17g} {:.17g} 0 {:.17g} {:.17g} 0 {:.17g} {:.17g} {:.17g} 0 {:.17g} {} {}\n",
          species == 0 ? "H" : "He", s.position[2 * k], s.position[2 * k + 1], vx, vy, m, m * vx,
          m * vy, r, id, species_name(species));
    }
    out_.write(block);
  }
  void finish() override { out_.close(); }

 private:
  const PackingRun& run_;
  CheckedTextFile out_;
};

}  // namespace

std::unique_ptr<PackingWriter> make_xyz_writer(const fs::path& folder, const PackingRun& run) {
  return std::make_unique<XyzWriter>(folder, run);
}

}  // namespace wetsim
