#include "io/result_json.h"

#include <cmath>

#include "contract/result_checksum.h"
#include "engine/critical_forces.h"

namespace wetsim {
namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

nlohmann::json common(const Engine& e, const std::string& hash) {
  const State& s = e.state();
  nlohmann::json j;
  j["spec_hash"] = hash;
  j["n_disks"] = s.size();
  j["phi_actual"] = e.phi_actual();
  j["dt"] = e.dt();
  j["integrator"] = e.spec().numerics.integrator;
  j["steps_taken"] = s.step;
  const double ps = static_cast<double>(s.step) * static_cast<double>(s.size());
  j["performance"] = {{"wall_seconds", s.wall_seconds},
                      {"particle_steps_per_second", s.wall_seconds > 0 ? ps / s.wall_seconds : 0},
                      {"neighbour_rebuilds_this_session", e.forces().rebuilds()},
                      {"threads", e.forces().threads()}};
  return j;
}

}  // namespace

nlohmann::json result_json(const Engine& e, const std::string& hash) {
  const State& s = e.state();
  nlohmann::json j = common(e, hash);
  nlohmann::json steps = nlohmann::json::array();
  for (const StepSummary& st : s.finished_steps) {
    steps.push_back({{"stage", st.stage},
                     {"kind", step_kind_name(static_cast<StepKind>(st.kind))},
                     {"F_e", st.F_e},
                     {"t_start", st.t_start},
                     {"t_end", st.t_end},
                     {"dvy", number_or_null(st.dvy)},
                     {"dvy_harmonic", number_or_null(st.dvy_harmonic)},
                     {"rupture_rate_per_disk", st.rupture_rate},
                     {"arrest_time", st.arrest_time >= 0 ? nlohmann::json(st.arrest_time)
                                                         : nlohmann::json(nullptr)},
                     {"state", verdict_name(st.arrested)}});
  }
  j["steps"] = steps;
  const CriticalForces c = critical_forces(s.finished_steps, e.plan());
  nlohmann::json crit = nlohmann::json::object();
  if (c.F_s)
    crit["F_s"] = {{"estimate", c.F_s->estimate}, {"low", c.F_s->low}, {"high", c.F_s->high}};
  if (c.F_f)
    crit["F_f"] = {{"estimate", c.F_f->estimate}, {"low", c.F_f->low}, {"high", c.F_f->high}};
  j["critical"] = crit;
  const std::int32_t final_verdict =
      s.finished_steps.empty() ? 0 : s.finished_steps.back().arrested;
  j["final_state"] = verdict_name(final_verdict);
  bool fixed_only = true;
  for (const ForcingStep& p : e.plan()) fixed_only = fixed_only && p.kind == StepKind::kFixed;
  // A fixed-force run is "arrested" or "done" (fluid), or "undetermined" when its last step's
  // Delta v_y was not defined: never counted as fluid by the driver.
  j["status"] = !fixed_only          ? "done"
                : final_verdict == 1 ? "arrested"
                : final_verdict == 0 ? "done"
                                     : "undetermined";
  j["max_overlap"] = s.max_overlap_seen;
  j[wetcontract::kResultChecksumKey] = wetcontract::result_checksum(j);  // last: covers the rest
  return j;
}

nlohmann::json failure_json(const Engine& e, const std::string& hash, const std::string& error,
                            int exit_code) {
  nlohmann::json j = common(e, hash);
  j["status"] = "failed";
  j["error"] = error;
  j["exit_code"] = exit_code;
  j[wetcontract::kResultChecksumKey] = wetcontract::result_checksum(j);
  return j;
}

}  // namespace wetsim
