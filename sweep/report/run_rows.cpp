#include "report/run_rows.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "contract/result_document.h"
#include "report/run_history.h"

namespace wetsweep {
namespace {

using nlohmann::json;

// Twelve significant digits: what a force computed as start - k step carries (its last
// binary digits are rounding, 0.006500000000000001 is 0.0065), and far more than any
// measured value resolves. Empty for none.
std::string cell(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? fmt::format("{:.12g}", *v) : "";
}

// A CSV field: quoted, quotes doubled (a point label is JSON and holds commas).
std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

json or_null(const std::optional<double>& v) { return v && std::isfinite(*v) ? json(*v) : json(); }

}  // namespace

std::vector<RunRow> run_rows(const std::vector<wetstore::RunRecord>& runs,
                             const std::map<std::string, wetstore::RunResult>& results,
                             const std::map<std::string, std::string>& withheld) {
  std::vector<RunRow> rows;
  for (const wetstore::RunRecord& run : runs) {
    RunRow row;
    row.run = run;
    if (const auto w = withheld.find(run.run_id); w != withheld.end()) {
      row.withheld = w->second;
      rows.push_back(row);
      continue;
    }
    const auto res = results.find(run.run_id);
    if (res != results.end()) {
      row.outcome = res->second.outcome;
      row.F_s = res->second.F_s;
      row.F_f = res->second.F_f;
      try {
        const auto d = wetcontract::read_result(json::parse(res->second.result_json),
                                                "the stored result.json of " + run.run_id);
        row.phi_actual = d.phi_actual;
        row.dt = d.dt;
        row.n_disks = d.n_disks;
        row.build = d.build;
        if (!d.steps.empty() && d.steps.back().kind == "fixed") {
          const wetcontract::StepRecord& st = d.steps.back();
          row.F_e = st.F_e;
          row.dvy = st.dvy;
          row.arrest_time = st.arrest_time;
        }
      } catch (const std::exception&) {
        // A stored copy this build cannot read: the store's own columns still say the rest.
      }
    }
    rows.push_back(row);
  }
  return rows;
}

void print_runs_csv(const std::vector<RunRow>& rows, std::ostream& out) {
  out << "run_id,phi,epsilon,L,seed,point,state,outcome,F_e,dvy,arrest_time,F_s,F_s_low,"
         "F_s_high,F_f,F_f_low,F_f_high,phi_actual,dt,n_disks,attempts,wall_seconds,withheld,"
         "build,pair_kernel,host\n";
  for (const RunRow& r : rows) {
    const auto bracket = [](const std::optional<wetstore::CriticalValue>& c) {
      return c ? fmt::format("{},{},{}", cell(c->estimate), cell(c->low), cell(c->high)) : ",,";
    };
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                       r.run.run_id, cell(r.run.state_point.phi), cell(r.run.state_point.epsilon),
                       cell(r.run.state_point.L), r.run.seed, quoted(r.run.point_json),
                       wetstore::to_string(r.run.state), r.outcome.value_or(""), cell(r.F_e),
                       cell(r.dvy), cell(r.arrest_time), bracket(r.F_s), bracket(r.F_f),
                       cell(r.phi_actual), cell(r.dt),
                       r.n_disks ? std::to_string(*r.n_disks) : "", r.run.attempts,
                       cell(r.run.wall_seconds), r.withheld.empty() ? "" : quoted(r.withheld),
                       r.build ? quoted(r.build->build_label()) : "",
                       r.build ? r.build->pair_kernel : "", r.build ? quoted(r.build->host) : "");
  }
}

json runs_table_json(const std::vector<RunRow>& rows, const wetstore::Store* store) {
  json all = json::array();
  for (const RunRow& r : rows) {
    const auto bracket = [](const std::optional<wetstore::CriticalValue>& c) {
      return c ? json{{"estimate", c->estimate}, {"low", c->low}, {"high", c->high}} : json();
    };
    json j = {{"run_id", r.run.run_id},
              {"phi", r.run.state_point.phi},
              {"epsilon", r.run.state_point.epsilon},
              {"L", r.run.state_point.L},
              {"seed", r.run.seed},
              {"point", json::parse(r.run.point_json, nullptr, false)},
              {"state", wetstore::to_string(r.run.state)},
              {"outcome", r.outcome ? json(*r.outcome) : json()},
              {"F_e", or_null(r.F_e)},
              {"dvy", or_null(r.dvy)},
              {"arrest_time", or_null(r.arrest_time)},
              {"F_s", bracket(r.F_s)},
              {"F_f", bracket(r.F_f)},
              {"phi_actual", or_null(r.phi_actual)},
              {"dt", or_null(r.dt)},
              {"n_disks", r.n_disks ? json(*r.n_disks) : json()},
              {"attempts", r.run.attempts},
              {"wall_seconds", r.run.wall_seconds}};
    j["build"] = r.build ? wetcontract::write_document(*r.build) : json();
    if (!r.withheld.empty()) j["withheld"] = r.withheld;
    if (store) j["history"] = attempts_json(store->attempts(r.run.run_id));
    all.push_back(j);
  }
  return all;
}

std::map<std::string, json> fixed_force_points(const std::vector<RunRow>& rows,
                                               const std::set<std::string>& trials) {
  struct Acc {
    int arrested = 0, fluid = 0, undetermined = 0;
    std::vector<double> dvy, arrest_times;
    std::set<double> forces;
  };
  std::map<std::string, Acc> by_point;
  for (const RunRow& r : rows) {
    if (!r.F_e || !r.outcome || trials.count(r.run.run_id)) continue;
    Acc& a = by_point[r.run.point_json];
    a.forces.insert(*r.F_e);
    if (*r.outcome == wetcontract::kOutcomeArrested) {
      ++a.arrested;
      if (r.arrest_time) a.arrest_times.push_back(*r.arrest_time);
    } else if (*r.outcome == wetcontract::kOutcomeFluid) {
      ++a.fluid;
    } else {
      ++a.undetermined;
    }
    if (r.dvy && std::isfinite(*r.dvy)) a.dvy.push_back(*r.dvy);
  }
  std::map<std::string, json> out;
  for (auto& [point, a] : by_point) {
    json j = {{"arrested", a.arrested},
              {"fluid", a.fluid},
              {"undetermined", a.undetermined},
              {"F_e", std::vector<double>(a.forces.begin(), a.forces.end())},
              {"dvy_mean", json()},
              {"dvy_se", json()},
              {"dvy_n", a.dvy.size()},
              {"arrest_time_median", json()}};
    if (!a.dvy.empty()) {
      double mean = 0;
      for (double v : a.dvy) mean += v / static_cast<double>(a.dvy.size());
      j["dvy_mean"] = mean;
      if (a.dvy.size() > 1) {  // the sample standard deviation over sqrt(n), two passes
        double ss = 0;
        for (double v : a.dvy) ss += (v - mean) * (v - mean);
        const double n = static_cast<double>(a.dvy.size());
        j["dvy_se"] = std::sqrt(ss / (n - 1) / n);
      }
    }
    if (!a.arrest_times.empty()) {
      std::sort(a.arrest_times.begin(), a.arrest_times.end());
      const std::size_t n = a.arrest_times.size();
      j["arrest_time_median"] = n % 2 ? a.arrest_times[n / 2]
                                      : 0.5 * (a.arrest_times[n / 2 - 1] + a.arrest_times[n / 2]);
    }
    out[point] = j;
  }
  return out;
}

}  // namespace wetsweep
