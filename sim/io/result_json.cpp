#include "io/result_json.h"

#include <unistd.h>

#include <cmath>

#include "contract/result_checksum.h"
#include "engine/critical_forces.h"
#include "forces/full_pair_kernel.h"

namespace wetsim {
namespace {

using wetcontract::ResultDocument;

std::optional<double> defined(double v) {
  return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
}

std::optional<wetcontract::CriticalForce> critical_force(const std::optional<CriticalForce>& b) {
  if (!b) return std::nullopt;
  return wetcontract::CriticalForce{b->estimate, b->low, b->high};
}

ResultDocument common(const Engine& e, const std::string& hash,
                      const wetcontract::BuildRecord& build) {
  const State& s = e.state();
  ResultDocument d;
  d.spec_hash = hash;
  d.n_disks = static_cast<std::int64_t>(s.size());
  d.phi_actual = e.phi_actual();
  d.dt = e.dt();
  d.integrator = e.spec().numerics.integrator;
  d.steps_taken = s.step;
  d.build = build;
  const double ps = static_cast<double>(s.step) * static_cast<double>(s.size());
  d.performance = {s.wall_seconds, s.wall_seconds > 0 ? ps / s.wall_seconds : 0,
                   static_cast<std::int64_t>(e.forces().rebuilds()), e.forces().threads()};
  return d;
}

// The document with its checksum, the last member (it covers the rest).
nlohmann::json checksummed(const ResultDocument& d) {
  nlohmann::json j = wetcontract::write_document(d);
  j[wetcontract::kResultChecksumKey] = wetcontract::result_checksum(j);
  return j;
}

}  // namespace

wetcontract::BuildRecord session_build(const Engine& e, wetcontract::BuildRecord tool) {
  tool.pair_kernel = e.spec().numerics.pair_kernel == "full"
                         ? std::string("full-") + lanes_name(e.forces().lanes())
                         : e.spec().numerics.pair_kernel;
  char host[256] = {};
  tool.host = gethostname(host, sizeof host - 1) == 0 ? host : "unknown";
  return tool;
}

nlohmann::json result_json(const Engine& e, const std::string& hash,
                           const wetcontract::BuildRecord& build) {
  const State& s = e.state();
  ResultDocument d = common(e, hash, build);
  for (const StepSummary& st : s.finished_steps) {
    d.steps.push_back({st.stage, step_kind_name(static_cast<StepKind>(st.kind)), st.F_e,
                       st.t_start, st.t_end, defined(st.dvy), defined(st.dvy_harmonic),
                       st.rupture_rate,
                       st.arrest_time >= 0 ? std::optional<double>(st.arrest_time) : std::nullopt,
                       verdict_name(st.arrested)});
  }
  const CriticalForces c = critical_forces(s.finished_steps, e.plan());
  d.critical = {critical_force(c.F_s), critical_force(c.F_f)};
  // The run's outcome is its last step's verdict: for a fixed-force run, its answer. An
  // undetermined one (Delta v_y not defined) is never counted as fluid by the driver.
  d.outcome = verdict_name(s.finished_steps.empty() ? 0 : s.finished_steps.back().arrested);
  d.max_overlap = s.max_overlap_seen;
  return checksummed(d);
}

nlohmann::json failure_json(const Engine& e, const std::string& hash, const std::string& error,
                            int exit_code, const wetcontract::BuildRecord& build) {
  ResultDocument d = common(e, hash, build);
  d.status = wetcontract::kStatusFailed;
  d.error = error;
  d.exit_code = exit_code;
  return checksummed(d);
}

}  // namespace wetsim
