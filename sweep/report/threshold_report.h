// F_s per state point from the threshold model over all its protocol-I trials (bisection
// chains and design seeds alike; docs/estimating_Fs.md), for `wetsweep results`: the estimate
// at T_max with its 95 % interval, sigma, seeds and trials, F_s(T) at T_max/8 ... T_max, the
// not-converged mark, and the survival curve of each force.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <string>

#include "estimate/threshold_fit.h"
#include "estimate/threshold_trials.h"
#include "run_store.h"

namespace wetsweep {

// What a point's threshold model is fitted to: its trials and the horizon its estimate is
// read at (T_max for protocol-I trials; 1 for ramp brackets, whose verdicts have no time).
struct PointModelData {
  std::vector<ThresholdTrial> trials;
  double horizon = 0;
  bool ramp = false;
  std::size_t running = 0;    // protocol-I trials registered, not done yet
  double worker_seconds = 0;  // of the done ones
};
// How a point's model is fitted: for ramp brackets, a run's two verdicts (the step it flowed at,
// the step it arrested at) are one trajectory's, which cannot tell a within-packing noise from
// the spread over packings (FitOptions::one_bracket_per_trajectory).
FitOptions model_fit_options(const PointModelData& d);
// By point_json, withheld runs left out: ramp points first, trials of protocol-I points over them.
std::map<std::string, PointModelData> point_model_data(
    const wetstore::Store& store, std::int64_t study_id,
    const std::map<std::string, std::string>& withheld);

// By point_json; empty for a study without chains. Withheld runs are left out.
std::map<std::string, nlohmann::json> threshold_points(
    const wetstore::Store& store, std::int64_t study_id,
    const std::map<std::string, std::string>& withheld);

// A threshold estimate as JSON: `quantity` ("F_s", or "F_f" for fluidization.h) with its
// _low and _high, what the interval is ("interval"), method, note, sigma, seeds and trials.
nlohmann::json estimate_json(const ThresholdEstimate& e, const std::string& quantity = "F_s");
// Each seed's bracket at the estimate's horizon.
nlohmann::json brackets_json(const ThresholdEstimate& e);
// The run ids of `withheld` (run id -> why).
std::set<std::string> withheld_ids(const std::map<std::string, std::string>& withheld);

// What a table prints beside a model without a statistical interval ("" where it has one).
std::string fallback_mark(const nlohmann::json& model);

// One point's threshold model as JSON (what results --json gives under threshold_model).
nlohmann::json threshold_point_json(const std::vector<ThresholdTrial>& trials);

// `results --trials`: the points' protocol-I trials as CSV (trials_csv.h), withheld runs left
// out, for pooling with other studies' trials in `wetsweep estimate`.
void print_trials_csv(const wetstore::Store& store, std::int64_t study_id,
                      const std::map<std::string, std::string>& withheld, std::ostream& out);

// The table's section: one line per point, then F_s(T) per point.
// Points by their axes as a physicist names them ("phi 0.7 eps 0.01 L 18"), in numeric order;
// `labels` gives the name of a point's JSON (results: its state point with its other axes),
// else the point's own axes name it. sigma is shown with its interval, "<= hi" where the data
// cannot exclude no spread, "unresolved" where they bound it from neither side.
void print_threshold_table(const std::map<std::string, nlohmann::json>& points, std::ostream& out,
                           const std::map<std::string, std::string>& labels = {});
// A point's axes as text: "phi 0.65 L 18 F_e 0.01" (model.phi -> phi, ...); "-" for none.
std::string point_axes_text(const nlohmann::json& point);

}  // namespace wetsweep
