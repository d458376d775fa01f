#include "estimate/survival.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "estimate/threshold_likelihood.h"

namespace wetsweep {
namespace {

SurvivalCurve kaplan_meier(double F, std::vector<std::pair<double, bool>> times) {
  SurvivalCurve c;
  c.F = F;
  c.trials = static_cast<int>(times.size());
  std::sort(times.begin(), times.end());
  c.points.push_back({0, 1, 1, 1, c.trials, 0, 0});
  double S = 1, greenwood = 0;
  int at_risk = c.trials;
  for (std::size_t i = 0; i < times.size();) {
    const double t = times[i].first;
    int d = 0, censored = 0;
    for (; i < times.size() && times[i].first == t; ++i) (times[i].second ? d : censored) += 1;
    if (d > 0) {
      S *= 1.0 - static_cast<double>(d) / at_risk;
      if (at_risk > d)
        greenwood += static_cast<double>(d) / (static_cast<double>(at_risk) * (at_risk - d));
      SurvivalPoint p{t, S, 0, 1, at_risk, d, censored};
      if (S > 0 && S < 1) {
        // Var(log(-log S)) = greenwood / log(S)^2
        const double ls = std::log(S);
        const double half = kZ975 * std::sqrt(greenwood) / std::fabs(ls);
        p.low = std::exp(-std::exp(std::log(-ls) + half));
        p.high = std::exp(-std::exp(std::log(-ls) - half));
      } else if (S == 0) {
        p.low = 0;
        p.high = c.points.back().high;  // no variance left to estimate: keep the last bound
      }
      c.points.push_back(p);
    } else if (censored > 0) {
      SurvivalPoint p = c.points.back();
      p.t = t;
      p.at_risk = at_risk;
      p.arrested = 0;
      p.censored = censored;
      c.points.push_back(p);
    }
    at_risk -= d + censored;
  }
  return c;
}

}  // namespace

std::vector<SurvivalCurve> survival_by_force(const std::vector<ThresholdTrial>& trials) {
  std::map<double, std::vector<std::pair<double, bool>>> by_force;  // (time, arrested)
  for (const ThresholdTrial& t : longest_per_force(trials)) {
    by_force[t.F].push_back(t.arrested ? std::pair{t.arrest_time, true}
                                       : std::pair{t.length, false});
  }
  std::vector<SurvivalCurve> out;
  for (auto& [F, times] : by_force) out.push_back(kaplan_meier(F, std::move(times)));
  return out;
}

}  // namespace wetsweep
