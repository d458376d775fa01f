#include "tools/ladder_verdict.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace wetsim {

std::vector<LadderVerdict> ladder_verdicts(const std::vector<LadderRung>& rungs, double tolerance) {
  std::map<std::pair<std::string, double>, std::vector<LadderRung>> groups;
  for (const LadderRung& r : rungs) groups[{r.integrator, r.exponent}].push_back(r);
  std::vector<LadderVerdict> out;
  for (auto& [key, g] : groups) {
    std::sort(g.begin(), g.end(), [](const auto& a, const auto& b) { return a.dt < b.dt; });
    LadderVerdict v;
    v.integrator = key.first;
    v.exponent = key.second;
    const LadderRung* ref = nullptr;
    for (const LadderRung& r : g) {
      if (r.stable) {
        ref = &r;
        break;
      }
    }
    if (ref == nullptr) {
      out.push_back(v);
      continue;
    }
    v.reference_dt = ref->dt;
    // Walk up from the smallest rung; the first rung that fails ends each criterion.
    bool dvy_ok = true, balance_ok = true;
    for (const LadderRung& r : g) {
      if (!r.stable) {
        dvy_ok = balance_ok = false;
        break;
      }
      const double noise = 2.0 * std::hypot(r.dvy_se, ref->dvy_se);
      const double allowed = std::max(tolerance * std::fabs(ref->dvy), noise);
      dvy_ok = dvy_ok && std::fabs(r.dvy - ref->dvy) <= allowed;
      balance_ok = balance_ok && r.balance_residual <= tolerance;
      if (dvy_ok) v.dt_dvy = r.dt;
      if (balance_ok) v.dt_balance = r.dt;
    }
    v.dt = std::min(v.dt_dvy, v.dt_balance);
    out.push_back(v);
  }
  return out;
}

std::vector<LadderRung> read_ladder_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the ladder CSV");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string h; std::getline(ss, h, ',');) header.push_back(h);
  }
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(path + ": no column " + name);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t c_scene = column("scene"), c_int = column("integrator"),
                    c_a = column("exponent"), c_dt = column("dt"), c_status = column("status"),
                    c_dvy = column("dvy"), c_se = column("dvy_se"),
                    c_bal = column("balance_residual");
  std::vector<LadderRung> rungs;
  for (int n = 2; std::getline(in, line); ++n) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    while (f.size() < header.size()) f.emplace_back();
    if (f[c_scene] != "capillary") continue;
    try {
      LadderRung r;
      r.integrator = f[c_int];
      r.exponent = std::stod(f[c_a]);
      r.dt = std::stod(f[c_dt]);
      r.stable = f[c_status] == "ok";
      if (r.stable) {
        r.dvy = std::stod(f[c_dvy]);
        r.dvy_se = std::stod(f[c_se]);
        r.balance_residual = std::stod(f[c_bal]);
      }
      rungs.push_back(r);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": line " + std::to_string(n) + " is not a ladder row");
    }
  }
  return rungs;
}

}  // namespace wetsim
