#include "report/hysteresis.h"

#include <cmath>

#include "estimate/threshold_fit.h"

namespace wetsweep {

std::map<std::string, nlohmann::json> hysteresis_points(
    const std::vector<wetstore::RunRecord>& runs,
    const std::map<std::string, wetstore::RunResult>& results,
    const std::map<std::string, std::string>& withheld) {
  std::map<std::string, std::vector<double>> widths;
  for (const wetstore::RunRecord& r : runs) {
    if (r.state != wetstore::RunState::kDone || withheld.count(r.run_id)) continue;
    const auto res = results.find(r.run_id);
    if (res == results.end() || !res->second.F_s || !res->second.F_f) continue;
    widths[r.point_json].push_back(res->second.F_f->estimate - res->second.F_s->estimate);
  }
  std::map<std::string, nlohmann::json> out;
  for (const auto& [point, w] : widths) {
    const int n = static_cast<int>(w.size());
    double mean = 0;
    for (double x : w) mean += x / n;
    nlohmann::json j = {{"n", n}, {"width", mean}};
    double ss = 0;
    for (double x : w) ss += (x - mean) * (x - mean);
    const double se = n > 1 ? std::sqrt(ss / (n - 1) / n) : 0.0;
    if (se > 0) {
      const double t = student_t975(n - 1);
      j["se"] = se;
      j["low"] = mean - t * se;
      j["high"] = mean + t * se;
      j["interval"] = "95 %: mean -+ t_{n-1} se over the runs, each run's own F_f - F_s";
    } else {
      j["se"] = nullptr;
      j["low"] = nullptr;
      j["high"] = nullptr;
      j["interval"] = n > 1 ? "none: every run gave the same width (the ramps' step resolves no spread)"
                            : "none: one run";
    }
    out[point] = j;
  }
  return out;
}

}  // namespace wetsweep
