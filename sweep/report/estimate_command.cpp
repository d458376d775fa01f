#include "report/estimate_command.h"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "report/threshold_report.h"
#include "report/trials_csv.h"

namespace wetsweep {

int print_estimate(const std::vector<std::string>& files, Format format, std::ostream& out,
                   std::ostream& err) {
  std::map<std::string, std::vector<ThresholdTrial>> by_point;
  for (const std::string& file : files) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec)) {
      err << fmt::format("wetsweep: {}: cannot read the trials file: is a directory\n", file);
      return 2;
    }
    std::ifstream in(file);
    if (!in) {
      err << fmt::format("wetsweep: {}: cannot read the trials file: {}\n", file,
                         std::strerror(errno));
      return 2;
    }
    try {
      read_trials_csv(in, file, by_point);
    } catch (const TrialsCsvError& e) {
      err << "wetsweep: " << e.what() << "\n";
      return 2;
    }
  }
  if (by_point.empty()) {
    err << "wetsweep: no trials in " << fmt::format("{}", fmt::join(files, ", ")) << "\n";
    return 2;
  }
  std::map<std::string, nlohmann::json> points;
  for (const auto& [point, trials] : by_point) points[point] = threshold_point_json(trials);
  if (format == Format::kJson) {
    nlohmann::json all = nlohmann::json::object();
    for (const auto& [point, j] : points) all[point] = j;
    out << all.dump(2) << "\n";
  } else {
    print_threshold_table(points, out);
  }
  return 0;
}

}  // namespace wetsweep
