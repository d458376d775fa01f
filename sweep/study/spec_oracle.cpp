#include "study/spec_oracle.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

#include "contract/spec_answer.h"

namespace wetsweep {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// "spec: model.phi: out of range (...)" -> {"model.phi", "out of range (...)"}
std::pair<std::string, std::string> split_error(const std::string& e) {
  const std::string prefix = "spec: ";
  if (e.rfind(prefix, 0) != 0) return {"", e};
  const auto colon = e.find(": ", prefix.size());
  if (colon == std::string::npos) return {"", e.substr(prefix.size())};
  return {e.substr(prefix.size(), colon - prefix.size()), e.substr(colon + 2)};
}

std::string where_in_study(const Study& s, const ExpandedRun& run, const std::string& path) {
  for (const auto& [axis, index] : run.origin) {
    if (path == axis->path || path.rfind(axis->path + ".", 0) == 0 ||
        path.rfind(axis->path + "[", 0) == 0) {
      return fmt::format("{}[{}]", axis->where, index);
    }
  }
  (void)s;
  return path.empty() ? "base" : "base." + path;
}

// wetsim spec --batch on the specs that `write` puts out, one JSON line each: its answers,
// one line each, in `text` (lines index it). Throws StudyError when wetsim fails or answers
// a different number of lines. Specs go through a file as text, so that no tree of them need
// be held while wetsim runs.
struct BatchAnswers {
  std::string text;
  std::vector<std::pair<std::size_t, std::size_t>> lines;  // start, length
  std::string wetsim;
  wetcontract::SpecReply reply(std::size_t k) const {
    const std::string where = fmt::format("{} spec --batch, answer {}", wetsim, k + 1);
    try {
      return wetcontract::read_spec_reply(
          json::parse(text.substr(lines[k].first, lines[k].second)), where);
    } catch (const std::exception& e) {  // not JSON, or not the contract's answer
      throw StudyError(fmt::format("{}: {}; is --wetsim right?", where, e.what()));
    }
  }
};

BatchAnswers ask_wetsim(const std::function<void(std::ostream&)>& write, std::size_t count,
                        const std::string& wetsim) {
  const fs::path tmp =
      fs::temp_directory_path() / fmt::format("wetsweep_specs_{}.jsonl", ::getpid());
  {
    std::ofstream out(tmp);
    write(out);
    if (!out) throw StudyError(fmt::format("{}: cannot write the expanded specs", tmp.string()));
  }
  const std::string cmd = fmt::format("'{}' spec --batch < '{}'", wetsim, tmp.string());
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw StudyError("cannot run " + wetsim);
  BatchAnswers a;
  a.wetsim = wetsim;
  char buf[65536];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) a.text.append(buf, n);
  const int rc = pclose(p);
  fs::remove(tmp);
  for (std::size_t start = 0; start < a.text.size();) {
    const std::size_t end = std::min(a.text.find('\n', start), a.text.size());
    a.lines.emplace_back(start, end - start);
    start = end + 1;
  }
  if (rc != 0 || a.lines.size() != count) {
    throw StudyError(fmt::format(
        "{} spec --batch failed (exit status {}, {} of {} answers); is --wetsim right?", wetsim,
        rc, a.lines.size(), count));
  }
  return a;
}

PlannedRun planned_from(wetcontract::SpecAnswer a, const json& point) {
  PlannedRun r;
  r.run_id = a.hash;
  r.canonical_text = a.spec.dump();  // as text: a tree costs several times more
  r.point = point;
  r.n_disks = static_cast<int>(a.n_disks);
  r.planned_steps = a.planned_steps;
  r.dt = a.dt;
  r.cost = static_cast<double>(r.n_disks) * static_cast<double>(r.planned_steps);
  r.threads = a.threads;
  r.seed = a.seed;
  r.stages = a.stages;
  r.state_point = {a.phi, a.epsilon, a.L};
  return r;
}

}  // namespace

json trial_forcing(const BisectionSettings& b, const json& base_forcing, double F_e) {
  json f = base_forcing.is_object() ? base_forcing : json::object();
  f["schedule"] = "fixed";
  f["F_e"] = F_e;
  f["duration"] = b.duration;
  f["early_stop"] = true;
  f["arrested_time"] = b.arrested_time;
  return f;
}

json trial_spec(const PlannedRun& trial_template, double F_e, std::optional<double> duration) {
  json spec = trial_template.canonical();
  json* stages = spec.contains("forcing") ? &spec["forcing"]["schedule"] : nullptr;
  if (!stages || !stages->is_array() || stages->size() != 1 ||
      (*stages)[0].value("schedule", "") != "fixed") {
    throw StudyError(fmt::format("run {}: a trial template must force one fixed stage",
                                 trial_template.run_id));
  }
  json& stage = (*stages)[0];
  stage["F_e"] = F_e;
  if (duration) stage["duration"] = *duration;
  return spec;
}

std::vector<PlannedRun> plan_specs(const std::vector<json>& specs, const std::vector<json>& points,
                                   const std::string& wetsim, const std::string& context) {
  if (specs.empty()) return {};
  const BatchAnswers answers = ask_wetsim(
      [&](std::ostream& out) {
        for (const json& s : specs) out << s.dump() << "\n";
      },
      specs.size(), wetsim);
  std::vector<PlannedRun> out;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    wetcontract::SpecReply reply = answers.reply(k);
    if (!reply.answer) throw StudyError(fmt::format("{}: {}", context, reply.error));
    out.push_back(planned_from(std::move(*reply.answer), points[k]));
  }
  return out;
}

std::vector<PlannedRun> plan_runs(const Study& study, const std::string& wetsim) {
  std::vector<ExpandedRun> runs = expand(study);
  if (study.bisection) {
    for (ExpandedRun& r : runs) {
      r.spec["forcing"] =
          trial_forcing(*r.bisection, r.spec.value("forcing", json::object()), r.bisection->low);
    }
  }
  // No spec is held as a tree longer than it must be: each expanded spec is written out and let
  // go, and each answer is parsed, kept as text and let go, one at a time (holding the trees, a
  // study of 10^5 runs peaked at 0.82 GB, and one of 10^6 at 8.3 GB).
  const BatchAnswers answers = ask_wetsim(
      [&](std::ostream& out) {
        for (ExpandedRun& r : runs) {
          out << r.spec.dump() << "\n";
          r.spec = json();
        }
      },
      runs.size(), wetsim);
  std::vector<PlannedRun> out;
  std::set<std::string> ids;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    wetcontract::SpecReply reply = answers.reply(k);
    if (!reply.answer) {
      const auto [path, why] = split_error(reply.error);
      throw StudyError(
          fmt::format("study {}: {}: {}", study.file, where_in_study(study, runs[k], path), why));
    }
    PlannedRun r = planned_from(std::move(*reply.answer), runs[k].point);
    const std::string mismatch = measurement_mismatch(study.measurement, r.stages);
    if (!mismatch.empty()) throw StudyError(fmt::format("study {}: {}", study.file, mismatch));
    r.bisection = runs[k].bisection;
    if (!ids.insert(r.run_id).second) continue;  // two axis combinations, one run
    out.push_back(std::move(r));
  }
  return out;
}

std::string find_wetsim(const std::string& override_path) {
  if (!override_path.empty()) return override_path;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    for (const fs::path& c :
         {self.parent_path().parent_path() / "sim" / "wetsim", self.parent_path() / "wetsim"}) {
      if (fs::exists(c)) return c.string();
    }
  }
  return "wetsim";
}

}  // namespace wetsweep
