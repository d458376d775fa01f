#include <fmt/format.h>

#include <cmath>
#include <unordered_map>

#include "tools/packing_writers.h"

namespace wetsim {
namespace {

namespace fs = std::filesystem;

constexpr int kVtkVertex = 1, kVtkLine = 3;  // VTK's cell type codes

// One ASCII DataArray of `values`, printed by `item`.
template <class T, class F>
std::string data_array(const char* type, const std::string& name, int components,
                       const std::vector<T>& values, F item) {
  std::string s = fmt::format("<DataArray type=\"{}\"{} NumberOfComponents=\"{}\" format=\"ascii\">\n",
                              type, name.empty() ? "" : " Name=\"" + name + "\"", components);
  for (const T& v : values) {
    s += item(v);
    s.push_back('\n');
  }
  return s + "</DataArray>\n";
}

class VtkWriter final : public PackingWriter {
 public:
  VtkWriter(const fs::path& folder, const PackingRun& run)
      : folder_(folder), run_(run) {
    fs::create_directories(folder_ / "packing");
    for (std::size_t k = 0; k < run_.ids.size(); ++k) row_of_[run_.ids[k]] = k;
  }

  void frame(const PackingFrame& f) override {
    const SnapshotFrame& s = *f.data;
    const std::size_t n = run_.radius.size(), bridges = s.bridges.size() / 2;
    const std::string name = fmt::format("packing/frame_{:06d}.vtu", f.index);
    std::vector<std::size_t> rows(n);
    for (std::size_t k = 0; k < n; ++k) rows[k] = k;
    auto g = [](double v) { return fmt::format("{:.17g}", v); };
    std::string x = "<?xml version=\"1.0\"?>\n"
                    "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                    "header_type=\"UInt64\">\n<UnstructuredGrid>\n<FieldData>\n";
    x += fmt::format("<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
                     "format=\"ascii\">{:.17g}</DataArray>\n",
                     s.time);
    x += fmt::format("<DataArray type=\"Float64\" Name=\"F_e\" NumberOfTuples=\"1\" "
                     "format=\"ascii\">{:.17g}</DataArray>\n",
                     f.F_e);
    x += fmt::format("<DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" "
                     "format=\"ascii\">{}</DataArray>\n</FieldData>\n",
                     s.step);
    x += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n + bridges);
    x += "<PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    x += data_array("Float64", "radius", 1, rows, [&](std::size_t k) {
      return g(run_.radius[static_cast<std::size_t>(run_.ids[k])]);
    });
    x += data_array("Float64", "velocity", 3, rows, [&](std::size_t k) {
      return g(s.velocity[2 * k]) + " " + g(s.velocity[2 * k + 1]) + " 0";
    });
    x += data_array("Int32", "species", 1, rows, [&](std::size_t k) {
      return std::to_string(run_.species[static_cast<std::size_t>(run_.ids[k])]);
    });
    x += data_array("Int32", "disk_id", 1, rows,
                    [&](std::size_t k) { return std::to_string(run_.ids[k]); });
    x += "</PointData>\n<Points>\n";
    x += data_array("Float64", "", 3, rows, [&](std::size_t k) {
      return g(s.position[2 * k]) + " " + g(s.position[2 * k + 1]) + " 0";
    });
    // Cells: a vertex per disk, then a line per bridge (between the two disks' points). A
    // bridge across the periodic boundary spans the box as a line: its cell's `wraps` is 1.
    std::vector<std::size_t> cells(n + bridges);
    for (std::size_t c = 0; c < cells.size(); ++c) cells[c] = c;
    auto ends = [&](std::size_t b) {
      return std::pair{row_of_.at(s.bridges[2 * b]), row_of_.at(s.bridges[2 * b + 1])};
    };
    x += "</Points>\n<CellData Scalars=\"cell_kind\">\n";
    x += data_array("Int32", "cell_kind", 1, cells,
                    [&](std::size_t c) { return std::string(c < n ? "0" : "1"); });
    x += data_array("Int32", "wraps", 1, cells, [&](std::size_t c) {
      if (c < n) return std::string("0");
      const auto [a, b] = ends(c - n);
      const double dx = std::abs(s.position[2 * a] - s.position[2 * b]);
      const double dy = std::abs(s.position[2 * a + 1] - s.position[2 * b + 1]);
      return std::string(dx > run_.L / 2 || dy > run_.L / 2 ? "1" : "0");
    });
    x += "</CellData>\n<Cells>\n";
    x += data_array("Int64", "connectivity", 1, cells, [&](std::size_t c) {
      if (c < n) return std::to_string(c);
      const auto [a, b] = ends(c - n);
      return fmt::format("{} {}", a, b);
    });
    x += data_array("Int64", "offsets", 1, cells, [&](std::size_t c) {
      return std::to_string(c < n ? c + 1 : n + 2 * (c - n + 1));
    });
    x += data_array("UInt8", "types", 1, cells,
                    [&](std::size_t c) { return std::to_string(c < n ? kVtkVertex : kVtkLine); });
    x += "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    write(folder_ / name, x);
    series_ += fmt::format("<DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                           s.time, name);
  }

  void finish() override {
    write(folder_ / "packing.pvd",
          "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" "
          "byte_order=\"LittleEndian\">\n<Collection>\n" +
              series_ + "</Collection>\n</VTKFile>\n");
  }

 private:
  static void write(const fs::path& path, const std::string& text) {
    CheckedTextFile out(path);
    out.write(text);
    out.close();
  }

  fs::path folder_;
  const PackingRun& run_;
  std::unordered_map<std::int32_t, std::size_t> row_of_;
  std::string series_;
};

}  // namespace

std::unique_ptr<PackingWriter> make_vtk_writer(const fs::path& folder, const PackingRun& run) {
  return std::make_unique<VtkWriter>(folder, run);
}

}  // namespace wetsim
