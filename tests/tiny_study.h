// What the command-line tests share to set up a study: the tiny ramp study they launch (L = 12,
// 124 to 132 disks, a ramp down from 0.04 to 0.02 in steps of 0.01, `hold` tau at each force:
// about 0.2 s per run at hold 2), and reading a file back whole.
#pragma once

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace wetsim::testing {

inline nlohmann::json tiny_ramp_study(const std::string& name, double hold) {
  return {{"name", name},
          {"measurement", "F_s"},
          {"base",
           {{"model", {{"L", 12}}},
            {"preparation", {{"inflation_time", 5}}},
            {"forcing",
             {{"schedule", "ramp"}, {"start", 0.04}, {"stop", 0.02}, {"step", 0.01},
              {"hold", hold}, {"initial_hold", hold}}}}}};
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace wetsim::testing
