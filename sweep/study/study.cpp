// Reading a study definition: its top-level keys, axes and zipped groups, and the settings of
// the adaptive measurements. Only the structure is judged here; what a spec field may hold
// is wetsim's to say (spec_oracle.h). Expansion into runs lives in study_expand.cpp.
#include "study/study.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "contract/json_depth.h"
#include "contract/nearest_word.h"
#include "study/study_fields.h"

namespace wetsweep {
namespace {

constexpr double kMaxAxisValues = 100000;  // values of one range
constexpr double kMaxStudyRuns = 1e6;      // runs one study may expand to

using nlohmann::json;

class StudyReader {
 public:
  explicit StudyReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& path, const std::string& why) const {
    throw StudyError(fmt::format("study {}: {}: {}", file_, path, why));
  }
  std::string show(const json& v) const { return show_value(v); }

  // A list [v, ...] or an inclusive range {"from", "to", "step"} of numbers.
  std::vector<json> values(const json& v, const std::string& path) const {
    std::vector<json> out;
    if (v.is_array()) {
      if (v.empty()) fail(path, "empty axis (give at least one value)");
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (v[i].is_object() || v[i].is_array() || v[i].is_null()) {
          fail(
              fmt::format("{}[{}]", path, i),
              fmt::format("wrong type (got {}; allowed: a number, string or boolean)", show(v[i])));
        }
        out.push_back(v[i]);
      }
      return out;
    }
    if (!v.is_object()) {
      fail(path, fmt::format("wrong type (got {}; allowed: a list of values or a range "
                             "{{\"from\", \"to\", \"step\"}})",
                             show(v)));
    }
    for (const auto& [k, x] : v.items()) {
      if (k != "from" && k != "to" && k != "step") {
        fail(path + "." + k, unknown_key(k, {"from", "to", "step"}));
      }
      if (!x.is_number())
        fail(path + "." + k, fmt::format("wrong type (got {}; allowed: number)", show(x)));
    }
    if (!v.contains("from") || !v.contains("to")) fail(path, "a range needs \"from\" and \"to\"");
    const bool integral = v["from"].is_number_integer() && v["to"].is_number_integer() &&
                          (!v.contains("step") || v["step"].is_number_integer());
    const double from = v["from"].get<double>(), to = v["to"].get<double>();
    const double step = v.contains("step") ? v["step"].get<double>() : 1.0;
    if (!(step > 0)) fail(path + ".step", fmt::format("must be > 0 (got {})", step));
    if (to < from) fail(path, fmt::format("empty range: to = {} is below from = {}", to, from));
    // Counted in double: (to - from) / step may be far beyond any integer (or infinite).
    const double count = std::floor((to - from) / step + 1e-9);
    if (!(count <= kMaxAxisValues - 1)) {
      fail(path, fmt::format("more than {} values", kMaxAxisValues));
    }
    const auto n = static_cast<long long>(count);
    for (long long k = 0; k <= n; ++k) {
      if (integral) {
        out.emplace_back(v["from"].get<long long>() + k * v.value("step", 1LL));
      } else {
        out.emplace_back(from + static_cast<double>(k) * step);
      }
    }
    return out;
  }

 private:
  std::string file_;
};

void only_keys(const StudyReader& r, const json& obj, const std::string& path,
               const std::set<std::string>& keys) {
  if (!obj.is_object()) r.fail(path, "wrong type (allowed: object)");
  for (const auto& [k, v] : obj.items()) {
    if (!keys.count(k)) r.fail(path + "." + k, unknown_key(k, {keys.begin(), keys.end()}));
  }
}

// The "bisection" and "branches" objects, each required by its measurement and refused
// elsewhere.
void read_adaptive(const StudyReader& r, const json& j, Study& s) {
  const FieldReader::Fail fail = [&r](const std::string& path, const std::string& why) {
    r.fail(path, why);
  };
  const bool design = s.measurement == "F_s_design";
  const bool bis = s.measurement == "F_s_bisection" || design, br = s.measurement == "F_f_branches";
  if (j.contains("bisection") && !bis) {
    r.fail("bisection", "only allowed with measurement \"F_s_bisection\" or \"F_s_design\"");
  }
  if (j.contains("design") && !design) {
    r.fail("design", "only allowed with measurement \"F_s_design\"");
  }
  if (j.contains("branches") && !br) {
    r.fail("branches", "only allowed with measurement \"F_f_branches\"");
  }
  if (bis) {
    if (!j.contains("bisection")) {
      r.fail("bisection", fmt::format("{} (measurement \"{}\")", missing(j, "bisection"), s.measurement));
    }
    const json& b = j["bisection"];
    BisectionSettings x;
    FieldReader fields(b, "bisection", fail);
    visit_bisection(fields, x, design);
    fields.finish();
    if (const auto p = bisection_relation_problem(x)) r.fail("bisection." + p->first, p->second);
    // The planner writes each trial's forcing; only the arrest thresholds may come from base.
    // Spec version 1's arrest_rupture_rate passes here so that wetsim, the one judge of a
    // spec, refuses it with the key that replaced it.
    if (s.base.contains("forcing")) {
      only_keys(r, s.base["forcing"], "base.forcing",
                {"arrest_rupture_rate_per_disk", "arrest_dvy", "arrest_rupture_rate"});
    }
    s.bisection = x;
  }
  if (design) {
    DesignOptions d;
    const json o = j.value("design", json::object());
    FieldReader fields(o, "design", fail);
    visit_design(fields, d);
    fields.finish();
    if (d.target >= 1) r.fail("design.target", fmt::format("must be below 1 (got {})", d.target));
    s.design = d;
  }
  if (br) {
    if (!j.contains("branches"))
      r.fail("branches", fmt::format("{} (measurement \"F_f_branches\")", missing(j, "branches")));
    const json& b = j["branches"];
    BranchSettings x;
    FieldReader fields(b, "branches", fail);
    visit_branches(fields, x);
    fields.finish();
    s.branches = x;
  }
}

}  // namespace

Study study_from_json(const json& j, const std::string& file) {
  const StudyReader r(file);
  if (!j.is_object()) r.fail("(top level)", "a study is a JSON object");
  static const std::set<std::string> kKeys = {
      "name",      "description", "measurement", "base",    "axes",  "zip",    "max_attempts",
      "bisection", "design",      "branches",    "figures", "slurm", "notify",  "$schema"};
  for (const auto& [k, v] : j.items()) {
    if (!kKeys.count(k)) r.fail(k, unknown_key(k, {kKeys.begin(), kKeys.end()}));
  }
  // An editor's pointer to the schema (study_schema.h); it changes nothing of the study, so
  // the definition the store keeps leaves it out.
  if (j.contains("$schema") && !j["$schema"].is_string()) {
    r.fail("$schema", "wrong type (allowed: a string, the schema's path or URI)");
  }
  Study s;
  s.file = file;
  s.definition = j;
  s.definition.erase("$schema");
  if (!j.contains("name")) r.fail("name", missing(j, "name"));
  if (!j["name"].is_string() || j["name"].get<std::string>().empty()) {
    r.fail("name", "not a non-empty string");
  }
  s.name = j["name"];
  // Any text a line can show: the store binds it as a value, and figure files get a safe stem
  // of it (plot_command.cpp). No control character, nothing a terminal line cannot hold.
  if (s.name.size() > kMaxStudyNameBytes) {
    r.fail("name", fmt::format("{} bytes, more than {}", s.name.size(), kMaxStudyNameBytes));
  }
  for (const char c : s.name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      r.fail("name", fmt::format("{} holds a control character", show_value(j["name"])));
    }
  }
  const auto named = [](const auto& list, const json& v) {
    return v.is_string() && std::find(list.begin(), list.end(), v.get<std::string>()) != list.end();
  };
  if (!named(kMeasurements, j.value("measurement", json("F_s")))) {
    r.fail("measurement",
           fmt::format("got {}; allowed: \"F_s\", \"F_s_F_f\", \"fixed\", \"F_s_bisection\", "
                       "\"F_s_design\", \"F_f_branches\"",
                       show_value(j["measurement"])));
  }
  s.measurement = j.value("measurement", std::string("F_s"));
  s.base = j.value("base", json::object());
  if (!s.base.is_object()) r.fail("base", "wrong type (allowed: a run spec object)");
  read_adaptive(r, j, s);
  if (j.contains("slurm")) s.slurm = read_slurm_options(j["slurm"], file);
  if (j.contains("figures")) {  // which figures `wetsweep plot` draws for this study
    if (!j["figures"].is_array()) r.fail("figures", "wrong type (allowed: a list of names)");
    for (std::size_t i = 0; i < j["figures"].size(); ++i) {
      const json& f = j["figures"][i];
      if (!named(kFigureNames, f)) {
        r.fail(
            fmt::format("figures[{}]", i),
            fmt::format("got {}; allowed: fig1, fig2, fig3, fig45, fig6, fig7, fig8", r.show(f)));
      }
    }
  }
  if (j.contains("max_attempts")) {
    if (!j["max_attempts"].is_number_integer() || j["max_attempts"].get<int>() < 1) {
      r.fail("max_attempts", "must be an integer >= 1");
    }
    s.max_attempts = j["max_attempts"];
  }
  if (j.contains("notify")) {  // run through /bin/sh: one line of text, nothing else
    const json& n = j["notify"];
    if (!n.is_string() || n.get<std::string>().empty() || n.get<std::string>().size() > 4096 ||
        n.get<std::string>().find_first_of(std::string("\0\n", 2)) != std::string::npos) {
      r.fail("notify", fmt::format("got {}; allowed: one line of shell command, at most 4096 "
                                   "characters",
                                   r.show(n)));
    }
  }
  // What a value of a spec field may be (phi, epsilon, a seed) is wetsim's to judge
  // (spec_oracle.h): plan_runs reports its verdict at the axis entry that gave the value.
  std::set<std::string> seen;
  auto add_axis = [&](Axis a) {
    if (!seen.insert(a.path).second) r.fail(a.where, "this field is already an axis");
    return a;
  };
  if (j.contains("axes")) {
    if (!j["axes"].is_object()) r.fail("axes", "wrong type (allowed: object of field: values)");
    for (const auto& [k, v] : j["axes"].items()) {
      const std::string where = "axes." + k;
      s.factors.push_back({add_axis({k, r.values(v, where), where})});
    }
  }
  if (j.contains("zip")) {
    if (!j["zip"].is_array()) r.fail("zip", "wrong type (allowed: a list of groups)");
    for (std::size_t g = 0; g < j["zip"].size(); ++g) {
      const json& group = j["zip"][g];
      const std::string gpath = fmt::format("zip[{}]", g);
      if (!group.is_object() || group.empty()) r.fail(gpath, "a group is a non-empty object");
      std::vector<Axis> zipped;
      for (const auto& [k, v] : group.items()) {
        const std::string where = gpath + "." + k;
        zipped.push_back(add_axis({k, r.values(v, where), where}));
        if (zipped.back().values.size() != zipped.front().values.size()) {
          r.fail(where, fmt::format("{} values, but {} has {}: zipped axes go together",
                                    zipped.back().values.size(), zipped.front().where,
                                    zipped.front().values.size()));
        }
      }
      s.factors.push_back(std::move(zipped));
    }
  }
  // The product of the factors, before anything expands it.
  double runs = 1;
  for (const auto& f : s.factors) runs *= static_cast<double>(f.front().values.size());
  if (runs > kMaxStudyRuns) {
    r.fail(j.contains("axes") ? "axes" : "zip",
           fmt::format("{:.3g} runs in all, more than {} (split the study)", runs, kMaxStudyRuns));
  }
  return s;
}

Study read_study(const std::string& file) {
  // The reason, not only the fact: a typo in the path, a folder, a file without read permission.
  if (std::filesystem::is_directory(file))
    throw StudyError(fmt::format("study {}: cannot read the file: is a directory", file));
  std::ifstream in(file);
  if (!in)
    throw StudyError(fmt::format("study {}: cannot read the file: {}", file, std::strerror(errno)));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw StudyError(fmt::format("study {}: cannot read the file: read error", file));
  if (wetcontract::json_nesting_depth(text) > wetcontract::kMaxJsonDepth) {
    throw StudyError(fmt::format("study {}: nests arrays and objects more than {} deep", file,
                                 wetcontract::kMaxJsonDepth));
  }
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw StudyError(fmt::format("study {}: the file is empty (a study is a JSON object with "
                                 "\"name\", \"base\" and \"axes\"; docs/studies.md)",
                                 file));
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // The parser quotes what it last read, which may be the whole (huge) line: cut it short.
    throw StudyError(fmt::format("study {}: not valid JSON: {:.200}", file, e.what()));
  }
  return study_from_json(j, file);
}

}  // namespace wetsweep
