#include <fmt/format.h>


#include "tools/packing_writers.h"

namespace wetsim {
namespace {

namespace fs = std::filesystem;

class LammpsWriter final : public PackingWriter {
 public:
  LammpsWriter(const fs::path& folder, const PackingRun& run)
      : run_(run), out_(folder / "packing.dump") {}
  void frame(const PackingFrame& f) override {
    const SnapshotFrame& s = *f.data;
    const std::size_t n = run_.radius.size();
    // pp pp ff: periodic in x and y, a fixed thin slab in z.
    std::string block = fmt::format(
        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp ff\n"
        "0 {:.17g}\n0 {:.17g}\n{:.17g} {:.17g}\nITEM: ATOMS id type x y z vx vy vz radius\n",
        s.step, n, run_.L, run_.L, -run_.thickness / 2, run_.thickness / 2);
    for (std::size_t k = 0; k < n; ++k) {
      const std::int32_t id = run_.ids[k];
      block += fmt::format("{} {} {:.17g} {:.17g} 0 {:.17g} {:.17g} 0 {:.17g}\n", id + 1,
                           run_.species[static_cast<std::size_t>(id)] + 1, s.position[2 * k],
                           s.position[2 * k + 1], s.velocity[2 * k], s.velocity[2 * k + 1],
                           run_.radius[static_cast<std::size_t>(id)]);
    }
    out_.write(block);
  }
  void finish() override { out_.close(); }

 private:
  const PackingRun& run_;
  CheckedTextFile out_;
};

}  // namespace

std::unique_ptr<PackingWriter> make_lammps_writer(const fs::path& folder,
                                                  const PackingRun& run) {
  return std::make_unique<LammpsWriter>(folder, run);
}

}  // namespace wetsim
