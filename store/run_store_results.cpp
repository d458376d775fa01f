// Results of runs, and the per-state-point summaries (mean, standard error, n over seeds)
// computed from them.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "run_store.h"
#include "store_impl.h"

namespace wetstore {
namespace {

constexpr std::string_view kResultColumns =
    "x.run_id, x.outcome, x.Fs, x.Fs_low, x.Fs_high, x.Ff, x.Ff_low, x.Ff_high, "
    "x.particle_steps_per_second, x.result_json, x.files_stamp";

// A critical force occupies three columns starting at `first`; NULL estimate = not measured.
std::optional<CriticalValue> read_critical(const Statement& st, int first) {
  if (st.is_null(first)) return std::nullopt;
  return CriticalValue{st.column_double(first), st.column_double(first + 1),
                       st.column_double(first + 2)};
}

RunResult read_result(const Statement& st) {
  RunResult r;
  r.run_id = st.column_text(0);
  r.outcome = st.column_text(1);
  r.F_s = read_critical(st, 2);
  r.F_f = read_critical(st, 5);
  r.particle_steps_per_second = st.column_double(8);
  r.result_json = st.column_text(9);
  r.files_stamp = st.column_text(10);  // NULL (ingested before schema 10) reads as ""
  return r;
}

void bind_critical(Statement& st, int first, const std::optional<CriticalValue>& v) {
  if (v) {
    st.bind(first, v->estimate).bind(first + 1, v->low).bind(first + 2, v->high);
  } else {
    st.bind(first, std::nullopt).bind(first + 1, std::nullopt).bind(first + 2, std::nullopt);
  }
}

struct Moments {
  int n = 0;
  double mean = 0, se = 0;
};

// Two passes (mean, then squared deviations) rather than sums of squares: critical forces
// of one point agree to several digits, where the one-pass formula cancels catastrophically.
Moments moments(const std::vector<double>& xs) {
  Moments m;
  m.n = static_cast<int>(xs.size());
  if (m.n == 0) return m;
  double sum = 0;
  for (double x : xs) sum += x;
  m.mean = sum / m.n;
  if (m.n < 2) return m;
  double ss = 0;
  for (double x : xs) ss += (x - m.mean) * (x - m.mean);
  m.se = std::sqrt(ss / (m.n - 1)) / std::sqrt(static_cast<double>(m.n));
  // Equal values whose mean is not exactly representable leave a deviation of a few ulp:
  // that is no spread.
  bool all_equal = true;
  for (double x : xs) all_equal = all_equal && x == xs.front();
  if (all_equal) m.se = 0;
  return m;
}

struct PointValues {
  std::string point_json;
  StatePoint state_point;
  std::vector<double> Fs, Ff;
};

// Every F_s and F_f of a study by state point, leaving out the runs in `withheld` and the
// bisection chains with a trial among them.
std::vector<PointValues> collect_points(const Db& db, std::int64_t study,
                                        const std::set<std::string>& withheld) {
  // Ordered by point, then run id: each point's values arrive together and in a fixed
  // order, so the floating-point sums are reproducible.
  Statement sel(db,
                "SELECT COALESCE(s.point, r.point) AS p, r.phi, r.epsilon, r.L, x.Fs, x.Ff, "
                "r.run_id FROM results x JOIN runs r ON r.run_id = x.run_id "
                "JOIN study_runs s ON s.run_id = x.run_id AND s.study_id = ?1 "
                "ORDER BY p, r.run_id");
  sel.bind(1, study);
  std::vector<PointValues> points;
  while (sel.step()) {
    if (withheld.count(sel.column_text(6))) continue;
    std::string point = sel.column_text(0);
    if (points.empty() || points.back().point_json != point) {
      PointValues& p = points.emplace_back();
      p.point_json = std::move(point);
      p.state_point = sel.column_state_point(1);
    }
    if (auto fs = sel.column_optional_double(4)) points.back().Fs.push_back(*fs);
    if (auto ff = sel.column_optional_double(5)) points.back().Ff.push_back(*ff);
  }

  // Closed bisection chains: one F_s per chain, merged into the points by point text.
  // Ordered by point, then chain key (not chains()'s seed order): the order of the sums.
  Statement ch(db, fmt::format("SELECT {} FROM bisection_chains WHERE study_id = ?1 "
                               "AND state = ?2 ORDER BY point, chain",
                               kChainColumns));
  ch.bind(1, study).bind(2, to_string(ChainState::kClosed));
  Statement trials(db, "SELECT run_id FROM bisection_trials WHERE study_id = ?1 AND chain = ?2");
  while (ch.step()) {
    const BisectionChain c = read_chain(ch);
    bool intact = true;
    if (!withheld.empty()) {
      trials.bind(1, study).bind(2, c.chain);
      while (trials.step()) intact = intact && !withheld.count(trials.column_text(0));
      trials.reset();
    }
    if (!intact) continue;
    auto it = std::find_if(points.begin(), points.end(),
                           [&](const PointValues& p) { return p.point_json == c.point_json; });
    if (it == points.end()) {
      PointValues& p = points.emplace_back();
      p.point_json = c.point_json;
      p.state_point = c.state_point;
      it = points.end() - 1;
    }
    // A design's seeds give their point no midpoint each (kDesignChainPrefix).
    if (c.chain.rfind(kDesignChainPrefix, 0) != 0) it->Fs.push_back(c.midpoint());
  }
  return points;
}

PointSummary summarise(const PointValues& p) {
  const Moments fs = moments(p.Fs), ff = moments(p.Ff);
  PointSummary out;
  out.point_json = p.point_json;
  out.state_point = p.state_point;
  out.n_Fs = fs.n;
  out.Fs_mean = fs.mean;
  out.Fs_se = fs.se;
  out.n_Ff = ff.n;
  out.Ff_mean = ff.mean;
  out.Ff_se = ff.se;
  return out;
}

}  // namespace

void Store::store_result(const RunResult& result, std::int64_t last_checkpoint_step,
                         double wall_seconds, double finished_at) {
  transaction([&] {
    // REPLACE: a run recomputed after a fix supersedes its old result.
    Statement ins(impl_->db,
                  "INSERT OR REPLACE INTO results (run_id, outcome, Fs, Fs_low, Fs_high, Ff, "
                  "Ff_low, Ff_high, particle_steps_per_second, result_json, files_stamp) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
    ins.bind(1, result.run_id).bind(2, result.outcome);
    bind_critical(ins, 3, result.F_s);
    bind_critical(ins, 6, result.F_f);
    ins.bind(9, result.particle_steps_per_second).bind(10, result.result_json);
    if (result.files_stamp.empty()) {
      ins.bind(11, std::nullopt);
    } else {
      ins.bind(11, result.files_stamp);
    }
    ins.run();
    Statement done(impl_->db,
                   "UPDATE runs SET state = ?5, finished_at = ?2, wall_seconds = ?3, "
                   "last_checkpoint_step = ?4, pid = NULL, error = '', exit_code = 0 "
                   "WHERE run_id = ?1");
    done.bind_all(result.run_id, finished_at, wall_seconds, last_checkpoint_step,
                  to_string(RunState::kDone))
        .run();
    // Unreachable while foreign keys hold (the INSERT above needs the run), kept as a guard.
    if (impl_->db.changes() != 1) {
      throw StoreError(fmt::format("{}: no run {} in the store", path_, result.run_id));
    }
    close_attempt(impl_->db, result.run_id, RunState::kDone, "", 0, last_checkpoint_step,
                  finished_at);
  });
}

std::optional<RunResult> Store::result(const std::string& run_id) const {
  Statement st(impl_->db,
               fmt::format("SELECT {} FROM results x WHERE x.run_id = ?1", kResultColumns));
  st.bind(1, run_id);
  if (!st.step()) return std::nullopt;
  return read_result(st);
}

std::vector<RunResult> Store::results(std::int64_t study) const {
  Statement st(impl_->db, fmt::format("SELECT {} FROM results x JOIN study_runs s "
                                      "ON s.run_id = x.run_id AND s.study_id = ?1 "
                                      "ORDER BY x.run_id",
                                      kResultColumns));
  st.bind(1, study);
  std::vector<RunResult> out;
  while (st.step()) out.push_back(read_result(st));
  return out;
}

void Store::refresh_points(std::int64_t study) {
  transaction([&] {
    const std::vector<PointValues> points = collect_points(impl_->db, study, {});
    Statement del(impl_->db, "DELETE FROM state_points WHERE study_id = ?1");
    del.bind(1, study).run();
    Statement ins(impl_->db,
                  "INSERT INTO state_points (study_id, point, phi, epsilon, L, n_Fs, Fs_mean, "
                  "Fs_se, n_Ff, Ff_mean, Ff_se) "
                  "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)");
    for (const PointValues& p : points) {
      const Moments fs = moments(p.Fs), ff = moments(p.Ff);
      // A force no run of the point measured has no mean: NULL, not 0.
      auto mean = [](const Moments& m) { return m.n ? std::optional(m.mean) : std::nullopt; };
      auto se = [](const Moments& m) { return m.n ? std::optional(m.se) : std::nullopt; };
      ins.bind_all(study, p.point_json, p.state_point, fs.n, mean(fs), se(fs), ff.n, mean(ff),
                   se(ff))
          .run();
      ins.reset();
    }
  });
}

std::vector<PointSummary> Store::points_without(std::int64_t study,
                                                const std::set<std::string>& withheld) const {
  std::vector<PointSummary> out;
  for (const PointValues& p : collect_points(impl_->db, study, withheld))
    out.push_back(summarise(p));
  std::sort(out.begin(), out.end(), [](const PointSummary& a, const PointSummary& b) {
    const auto key = [](const PointSummary& p) {
      return std::tie(p.state_point.phi, p.state_point.epsilon, p.state_point.L, p.point_json);
    };
    return key(a) < key(b);
  });
  return out;
}

std::vector<std::string> Store::integrity_problems() const {
  Statement st(impl_->db, "PRAGMA integrity_check");
  std::vector<std::string> out;
  while (st.step()) {
    if (st.column_text(0) != "ok") out.push_back(st.column_text(0));
  }
  return out;
}

std::vector<PointSummary> Store::points(std::int64_t study) const {
  Statement st(impl_->db,
               "SELECT point, phi, epsilon, L, n_Fs, Fs_mean, Fs_se, n_Ff, Ff_mean, Ff_se "
               "FROM state_points WHERE study_id = ?1 ORDER BY phi, epsilon, L, point");
  st.bind(1, study);
  std::vector<PointSummary> out;
  while (st.step()) {
    PointSummary p;
    p.point_json = st.column_text(0);
    p.state_point = st.column_state_point(1);
    p.n_Fs = static_cast<int>(st.column_int64(4));
    p.Fs_mean = st.column_double(5);  // NULL (no measurement) reads as 0, with n_Fs = 0
    p.Fs_se = st.column_double(6);
    p.n_Ff = static_cast<int>(st.column_int64(7));
    p.Ff_mean = st.column_double(8);
    p.Ff_se = st.column_double(9);
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace wetstore
