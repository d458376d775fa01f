// Study definitions (studies/*.json): a base run spec and axes over any spec field, combined
// as a product, with zipped groups whose values go together (DESIGN section 1, issue 3).
//
//   {"name": "demo", "measurement": "F_s",
//    "base": {...a run spec, possibly partial...},
//    "axes": {"model.phi": [0.65, 0.70, 0.75], "preparation.seed": {"from": 1, "to": 2}},
//    "zip": [{"model.L": [18, 24], "forcing.hold": [300, 400]}],
//    "max_attempts": 3}
//
// measurement: "F_s" (the forcing holds a ramp down), "F_s_F_f" (a ramp down, then a ramp
// up) or "fixed" (fixed-force stages only). A range {"from", "to", "step"} is inclusive;
// "step" defaults to 1. The structure is validated here; every expanded spec is then
// validated by wetsim itself (spec_oracle.h), and its errors are reported at the study
// path they came from.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace wetsweep {

class StudyError : public std::runtime_error {  // "study FILE: <json path>: <reason>"
 public:
  using std::runtime_error::runtime_error;
};

struct Axis {
  std::string path;  // dotted spec path, e.g. "model.phi"
  std::vector<nlohmann::json> values;
  std::string where;  // where it was defined: "axes.model.phi" or "zip[0].model.L"
};

struct Study {
  std::string file;
  std::string name;
  std::string measurement;
  nlohmann::json base;
  std::vector<std::vector<Axis>> factors;  // each factor: one axis, or a zipped group
  int max_attempts = 3;
  nlohmann::json definition;  // the file's JSON as read
};

struct ExpandedRun {
  nlohmann::json spec;   // base with the axis values set (not yet canonical)
  nlohmann::json point;  // axis values except the seed: the state point
  std::vector<std::pair<const Axis*, std::size_t>> origin;  // which value of which axis
};

Study read_study(const std::string& file);
Study study_from_json(const nlohmann::json& j, const std::string& file);
std::vector<ExpandedRun> expand(const Study& s);

// Checks a canonical spec's forcing against the study's measurement; returns "" if it fits.
std::string measurement_mismatch(const std::string& measurement, const nlohmann::json& canonical);

// Sets a dotted path in a JSON object, creating objects on the way.
void set_path(nlohmann::json& j, const std::string& dotted, const nlohmann::json& value);

}  // namespace wetsweep
