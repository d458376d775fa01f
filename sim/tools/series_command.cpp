#include "tools/series_command.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "contract/exit_codes.h"
#include "contract/run_folder_files.h"
#include "io/h5_run_file.h"

namespace wetsim {

int print_series(const std::string& path, bool steps, std::ostream& out) {
  const std::string file = std::filesystem::is_directory(path)
                               ? (std::filesystem::path(path) / wetcontract::kRunFile).string()
                               : path;
  RunTable t;
  try {
    t = h5_read_table(file, steps);
  } catch (const std::exception& e) {
    std::cerr << "wetsim series: " << e.what() << "\n";
    return wetcontract::kExitIo;
  }
  std::string units;
  for (std::size_t c = 0; c < t.names.size(); ++c)
    units += fmt::format("{}{} [{}]", c ? ", " : "", t.names[c], t.units[c]);
  out << fmt::format("# {} of {}, one row per {}; units: {}\n", steps ? "forcing steps" : "time series",
                     file, steps ? "forcing step" : "output.series_every", units);
  for (std::size_t c = 0; c < t.names.size(); ++c) out << (c ? "," : "") << t.names[c];
  out << "\n";
  const std::size_t rows = t.columns.empty() ? 0 : t.columns.front().size();
  std::string line;
  for (std::size_t r = 0; r < rows; ++r) {
    line.clear();
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      line += fmt::format("{}{}", c ? "," : "", t.columns[c][r]);
    out << line << "\n";
  }
  out.flush();
  if (!out) {
    std::cerr << "wetsim series: cannot write the output\n";
    return wetcontract::kExitIo;
  }
  return wetcontract::kExitOk;
}

}  // namespace wetsim
