#include "study/study_warnings.h"

#include <fmt/format.h>

#include <set>
#include <utility>

namespace wetsweep {

std::vector<std::string> study_warnings(const Study& study) {
  std::vector<std::string> out;
  if (!study.bisection) return out;
  std::set<std::pair<double, double>> short_at;  // (L, duration) where the default is longer
  for (const ExpandedRun& run : expand(study)) {
    if (!run.bisection || !run.spec.contains("model") || !run.spec["model"].is_object()) continue;
    const auto L = run.spec["model"].find("L");
    if (L == run.spec["model"].end() || !L->is_number()) continue;
    if (run.bisection->duration < default_trial_duration(L->get<double>())) {
      short_at.insert({L->get<double>(), run.bisection->duration});
    }
  }
  for (const auto& [L, duration] : short_at) {
    out.push_back(fmt::format(
        "study {}: bisection.duration = {:g} tau is below the default max(1000, {:g} L) = {:g} "
        "tau at L = {:g}: a packing near F_s may arrest after the trial ends, so the F_s(T) "
        "measured lies above the long-time F_s (docs/estimating_Fs.md, \"The estimand\")",
        study.file, duration, kTrialTauPerL, default_trial_duration(L), L));
  }
  return out;
}

}  // namespace wetsweep
