// Study definitions (studies/*.json): a base run spec and axes over any spec field, combined
// as a product, with zipped groups whose values go together (docs/architecture.md, "The life of a
// run").
//
//   {"name": "demo", "measurement": "F_s",
//    "base": {...a run spec, possibly partial...},
//    "axes": {"model.phi": [0.65, 0.70, 0.75], "preparation.seed": {"from": 1, "to": 2}},
//    "zip": [{"model.L": [18, 24], "forcing.hold": [300, 400]}],
//    "max_attempts": 3}
//
// measurement: "F_s" (the forcing holds a ramp down), "F_s_F_f" (a ramp down, then a ramp
// up), "fixed" (fixed-force stages only), "F_s_bisection" (with a "bisection" object: the
// driver plans fixed-force trials) or "F_f_branches" (with a "branches" object: ramp-up
// branches from each run's solidified end). A range {"from", "to", "step"} is inclusive;
// "step" defaults to 1. The structure is validated here; every expanded spec is then
// validated by wetsim itself (spec_oracle.h), and its errors are reported at the study
// path they came from.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "contract/spec_answer.h"
#include "study/slurm_options.h"
#include "study/study_messages.h"
#include "study/study_settings.h"

namespace wetsweep {

class StudyError : public std::runtime_error {  // "study FILE: <json path>: <reason>"
 public:
  using std::runtime_error::runtime_error;
};

// What "measurement" and "figures" may name, for the reader and the schema (study_schema.h).
inline constexpr std::array<std::string_view, 6> kMeasurements{
    "F_s", "F_s_F_f", "fixed", "F_s_bisection", "F_s_design", "F_f_branches"};
inline constexpr std::array<std::string_view, 7> kFigureNames{"fig1", "fig2", "fig3", "fig45",
                                                              "fig6", "fig7", "fig8"};
inline constexpr std::size_t kMaxStudyNameBytes = 100;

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
  std::optional<BisectionSettings> bisection;  // measurement "F_s_bisection" or "F_s_design"
  std::optional<DesignOptions> design;         // measurement "F_s_design"
  std::optional<BranchSettings> branches;      // measurement "F_f_branches"
  SlurmOptions slurm;                          // "slurm": how runs go to a Slurm cluster
  nlohmann::json definition;                   // the file's JSON as read
};

struct ExpandedRun {
  nlohmann::json spec;   // base with the axis values set (not yet canonical)
  nlohmann::json point;  // axis values except the seed (and bisection.*): the state point
  std::vector<std::pair<const Axis*, std::size_t>> origin;  // which value of which axis
  // The study's bisection settings with this run's "bisection.*" axis values applied (an
  // axis or zip entry such as "bisection.low" sets a chain's bracket per state point).
  std::optional<BisectionSettings> bisection;
};

Study read_study(const std::string& file);
Study study_from_json(const nlohmann::json& j, const std::string& file);
std::vector<ExpandedRun> expand(const Study& s);

// Checks a spec's forcing stages (wetsim's answer, contract/spec_answer.h) against the study's
// measurement; returns "" if they fit.
std::string measurement_mismatch(const std::string& measurement,
                                 const std::vector<wetcontract::StageAnswer>& stages);

// Sets a dotted path in a JSON object, creating objects on the way; "a.b[1].c" goes through
// element 1 of the existing array a.b (throws StudyError if there is none).
void set_path(nlohmann::json& j, const std::string& dotted, const nlohmann::json& value);

}  // namespace wetsweep
