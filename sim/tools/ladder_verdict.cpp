#include "tools/ladder_verdict.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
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

namespace {

// A CSV file with a header line: the header's names and each line's fields, as strings.
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // padded to the header's width
  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(path + ": no column " + name);
    return static_cast<std::size_t>(it - header.begin());
  }
  // parse(fields) for each line; any exception it throws names the file and the line.
  template <class Parse>
  void each_row(const std::string& row_kind, Parse&& parse) const {
    for (std::size_t k = 0; k < rows.size(); ++k) {
      try {
        parse(rows[k]);
      } catch (const std::exception&) {
        throw std::runtime_error(path + ": line " + std::to_string(k + 2) + " is not " + row_kind);
      }
    }
  }
};

CsvTable read_csv(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the " + what);
  CsvTable t;
  t.path = path;
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) t.header.push_back(h);
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    while (f.size() < t.header.size()) f.emplace_back();
    t.rows.push_back(std::move(f));
  }
  return t;
}

}  // namespace

std::vector<LadderRung> read_ladder_csv(const std::string& path) {
  const CsvTable t = read_csv(path, "ladder CSV");
  const std::size_t c_scene = t.column("scene"), c_int = t.column("integrator"),
                    c_a = t.column("exponent"), c_dt = t.column("dt"),
                    c_status = t.column("status"), c_dvy = t.column("dvy"),
                    c_se = t.column("dvy_se"), c_bal = t.column("balance_residual");
  std::vector<LadderRung> rungs;
  t.each_row("a ladder row", [&](const std::vector<std::string>& f) {
    if (f[c_scene] != "capillary") return;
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
  });
  return rungs;
}

double fs_rung_error(const FsRung& r) { return std::max(r.Fs_se, 0.5 * r.tolerance); }

FsVerdict fs_ladder_verdict(const std::vector<FsRung>& rungs, double balance_tolerance) {
  std::map<double, std::vector<FsRung>> by_L;
  for (const FsRung& r : rungs) by_L[r.L].push_back(r);
  FsVerdict v;
  double dt_fs = std::numeric_limits<double>::infinity(), dt_balance = dt_fs;
  for (auto& [L, g] : by_L) {
    v.sizes.push_back(L);
    std::sort(g.begin(), g.end(), [](const FsRung& a, const FsRung& b) { return a.dt < b.dt; });
    double fs_ok = 0, balance_ok = 0;
    bool fs_on = true, balance_on = true;
    for (const FsRung& r : g) {
      // A rung without an F_s (no chain closed) agrees with nothing.
      const double allowed = 2.0 * std::hypot(fs_rung_error(r), fs_rung_error(g.front()));
      fs_on = fs_on && r.n > 0 && std::fabs(r.Fs - g.front().Fs) <= allowed;
      balance_on = balance_on && r.failed == 0 && r.worst_balance <= balance_tolerance;
      if (fs_on) fs_ok = r.dt;
      if (balance_on) balance_ok = r.dt;
    }
    // The smallest rung agrees with itself; a verdict needs a larger one to agree.
    if (g.size() < 2 || fs_ok <= g.front().dt) fs_ok = 0;
    dt_fs = std::min(dt_fs, fs_ok);
    dt_balance = std::min(dt_balance, balance_ok);
  }
  v.dt_Fs = std::isfinite(dt_fs) ? dt_fs : 0;
  v.dt_balance = std::isfinite(dt_balance) ? dt_balance : 0;
  v.dt = std::min(v.dt_Fs, v.dt_balance);
  return v;
}

std::vector<FsRung> read_fs_ladder_csv(const std::string& path) {
  const CsvTable t = read_csv(path, "F_s ladder CSV");
  const std::size_t c_L = t.column("L"), c_dt = t.column("dt"), c_n = t.column("n"),
                    c_fs = t.column("Fs"), c_se = t.column("Fs_se"), c_tol = t.column("tolerance"),
                    c_failed = t.column("failed"), c_bal = t.column("worst_balance");
  std::vector<FsRung> rungs;
  t.each_row("an F_s ladder row", [&](const std::vector<std::string>& f) {
    FsRung r;
    r.L = std::stod(f[c_L]);
    r.dt = std::stod(f[c_dt]);
    r.n = std::stoi(f[c_n]);
    r.tolerance = std::stod(f[c_tol]);
    r.failed = std::stoi(f[c_failed]);
    r.worst_balance = std::stod(f[c_bal]);
    if (r.n > 0) {
      r.Fs = std::stod(f[c_fs]);
      r.Fs_se = std::stod(f[c_se]);
    }
    rungs.push_back(r);
  });
  return rungs;
}

}  // namespace wetsim
