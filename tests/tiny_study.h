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

// A ramp that finds F_s at L = 12: from 0.04 down in steps of 0.01 to the transition, `hold`
// tau at each force (30: about 0.5 s a run), at phi 0.68 and 0.72 with seeds 1 to `seeds`.
inline nlohmann::json transition_ramp_study(const std::string& name, double hold,
                                            int seeds) {
  return {{"name", name},
          {"measurement", "F_s"},
          {"base",
           {{"model", {{"L", 12}}},
            {"preparation", {{"inflation_time", 5}}},
            {"forcing",
             {{"schedule", "ramp"},
              {"start", 0.04},
              {"stop", 0.0},
              {"stop_at_transition", true},
              {"step", 0.01},
              {"hold", hold},
              {"initial_hold", hold},
              {"arrest_rupture_rate_per_disk", 1.0 / 128}}}}},
          {"axes",
           {{"model.phi", {0.68, 0.72}}, {"preparation.seed", {{"from", 1}, {"to", seeds}}}}}};
}

// Two bisection chains at L = 12 (F_s ~ 0.01), two trials per round.
inline nlohmann::json tiny_bisection_study(const std::string& name) {
  return {{"name", name},
          {"measurement", "F_s_bisection"},
          {"base",
           {{"model", {{"L", 12}, {"phi", 0.7}}}, {"preparation", {{"inflation_time", 5}}}}},
          {"bisection",
           {{"low", 0.004},
            {"high", 0.032},
            {"tolerance", 0.004},
            {"duration", 200},
            {"arrested_time", 50},
            {"trials_per_round", 2}}},
          {"axes", {{"preparation.seed", {1, 2}}}}};
}

inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace wetsim::testing
