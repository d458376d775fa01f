// Run specification <-> JSON (DESIGN section 9).
//
// Each section is described once, by a `visit_*` template that lists its keys with their rules.
// The same description is walked by a Reader (validates and fills a struct) and by a Writer
// (emits the canonical JSON), so the writer can never emit a key the reader rejects or forget
// one it accepts. Checks that relate several fields live in the `check_*` functions, which
// only the parser runs.
#include "spec_json.h"

#include <fmt/format.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <span>
#include <string_view>
#include <utility>

#include "fnv_hash.h"

namespace wetsim {
namespace {

using nlohmann::json;
using Choices = std::span<const std::string_view>;

constexpr std::array<std::string_view, 2> kIntegrators{"verlet", "gear5"};
constexpr std::array<std::string_view, 3> kProtocols{"I", "II", "snapshot"};
constexpr std::array<std::string_view, 3> kStageKinds{"fixed", "ramp", "quench"};
constexpr double kInf = std::numeric_limits<double>::infinity();

// A JSON value as it appears in a message; long arrays or objects are cut short so that one
// bad field does not flood the terminal. Invalid UTF-8 is replaced rather than thrown about.
std::string show(const json& v) {
  // dump() would print a non-finite double (possible only in a json built in code) as null.
  if (v.is_number_float() && !std::isfinite(v.get<double>())) {
    return fmt::format("{}", v.get<double>());
  }
  std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
  constexpr std::size_t kMax = 60;
  if (s.size() > kMax) s = s.substr(0, kMax) + "...";
  return s;
}

// Every validation error goes through here, so they all read
// "spec: <path>: <reason> (got <value>; allowed: <what>)"; either part in brackets may be empty.
[[noreturn]] void fail_text(std::string_view path, std::string_view reason, std::string_view got,
                            std::string_view allowed) {
  std::string msg = fmt::format("spec: {}: {}", path.empty() ? "(root)" : path, reason);
  if (!got.empty() || !allowed.empty()) {
    msg += " (";
    if (!got.empty()) msg += fmt::format("got {}", got);
    if (!got.empty() && !allowed.empty()) msg += "; ";
    if (!allowed.empty()) msg += fmt::format("allowed: {}", allowed);
    msg += ")";
  }
  throw SpecError(msg);
}

[[noreturn]] void fail(std::string_view path, std::string_view reason, const json* got,
                       std::string_view allowed) {
  fail_text(path, reason, got == nullptr ? std::string() : show(*got), allowed);
}

// For checks across fields, which see the parsed double rather than the JSON text.
[[noreturn]] void fail(std::string_view path, std::string_view reason, double got,
                       std::string_view allowed) {
  fail_text(path, reason, fmt::format("{}", got), allowed);
}

std::string join(Choices choices) {
  std::string s;
  for (std::string_view c : choices) s += (s.empty() ? "" : ", ") + std::string(c);
  return s;
}

// An interval with open or closed ends; infinite ends mean "no bound".
struct Range {
  double lo = -kInf;
  bool lo_open = false;
  double hi = kInf;
  bool hi_open = false;

  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  // "number > 0" for one-sided ranges, "0 < phi < 0.9" for two-sided ones.
  std::string describe(std::string_view name) const {
    if (hi == kInf) return fmt::format("number {} {}", lo_open ? ">" : ">=", lo);
    return fmt::format("{} {} {} {} {}", lo, lo_open ? "<" : "<=", name, hi_open ? "<" : "<=", hi);
  }
};

constexpr Range positive() { return {0, true}; }
constexpr Range non_negative() { return {0, false}; }

// Reads the fields of one JSON object: typed, range-checked, with defaults left in place for
// absent keys. Remembers every key asked for, so that finish() can reject the rest by name
// and list what would have been accepted.
class Reader {
 public:
  Reader(const json& obj, std::string path) : obj_(obj), path_(std::move(path)) {
    if (!obj_.is_object()) fail(path_, "wrong type", &obj_, "object");
  }

  const std::string& path() const { return path_; }
  std::string key_path(std::string_view key) const {
    return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
  }

  // Marks `key` as known; the value, or nullptr when absent.
  const json* take(std::string_view key) {
    known_.emplace_back(key);
    const auto it = obj_.find(std::string(key));
    return it == obj_.end() ? nullptr : &*it;
  }
  const json* peek(std::string_view key) const {
    const auto it = obj_.find(std::string(key));
    return it == obj_.end() ? nullptr : &*it;
  }

  template <class Ok>
  void number(std::string_view key, double& out, std::string_view allowed, Ok ok) {
    const json* v = take(key);
    if (v == nullptr) {
      // Only stage durations have no valid default: say that they must be given.
      if (!ok(out)) fail(key_path(key), "missing", nullptr, allowed);
      return;
    }
    if (!v->is_number()) fail(key_path(key), "wrong type", v, allowed);
    const double x = v->get<double>();
    if (!std::isfinite(x)) fail(key_path(key), "not finite", v, allowed);
    if (!ok(x)) fail(key_path(key), "out of range", v, allowed);
    out = x == 0 ? 0.0 : x;  // -0.0 would canonicalise differently from 0.0
  }
  void number(std::string_view key, double& out, const Range& r) {
    number(key, out, r.describe(key), [&r](double x) { return r.contains(x); });
  }

  // Integers must be JSON integers: 2.0 is refused because a seed that came out of float
  // arithmetic is a bug upstream, and 2 and 2.0 would otherwise hash differently.
  template <class Int>
  void integer(std::string_view key, Int& out, Int lo, std::string_view allowed) {
    const json* v = take(key);
    if (v == nullptr) return;
    if (v->is_number_float()) fail(key_path(key), "must be an integer", v, allowed);
    if (!v->is_number_integer()) fail(key_path(key), "wrong type", v, allowed);
    Int x{};
    bool fits = false;
    if (v->is_number_unsigned()) {
      const auto u = v->get<std::uint64_t>();
      fits = std::in_range<Int>(u);
      x = static_cast<Int>(u);
    } else {
      const auto s = v->get<std::int64_t>();
      fits = std::in_range<Int>(s);
      x = static_cast<Int>(s);
    }
    if (!fits || x < lo) fail(key_path(key), "out of range", v, allowed);
    out = x;
  }

  void boolean(std::string_view key, bool& out) {
    const json* v = take(key);
    if (v == nullptr) return;
    if (!v->is_boolean()) fail(key_path(key), "wrong type", v, "true or false");
    out = v->get<bool>();
  }

  void choice(std::string_view key, std::string& out, Choices choices) {
    const json* v = take(key);
    if (v == nullptr) return;
    if (!v->is_string()) fail(key_path(key), "wrong type", v, join(choices));
    const auto& s = v->get_ref<const std::string&>();
    for (std::string_view c : choices) {
      if (s == c) {
        out = s;
        return;
      }
    }
    fail(key_path(key), "unknown value", v, join(choices));
  }

  void text(std::string_view key, std::string& out, std::string_view allowed) {
    const json* v = take(key);
    if (v == nullptr) return;
    if (!v->is_string()) fail(key_path(key), "wrong type", v, allowed);
    out = v->get<std::string>();
  }

  // Rejects keys nobody asked for; a typo must not silently run with a default.
  void finish() const {
    for (const auto& [key, value] : obj_.items()) {
      bool known = false;
      for (const std::string& k : known_) known = known || k == key;
      if (!known) {
        std::string allowed;
        for (const std::string& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
        fail(key_path(key), "unknown key", nullptr, allowed);
      }
    }
  }

 private:
  const json& obj_;
  std::string path_;
  std::vector<std::string> known_;
};

// Walks the same descriptions as Reader but writes every field. Doubles are stored as
// number_float whatever their value, so 18 and 18.0 in the input canonicalise identically.
class Writer {
 public:
  json& out() { return out_; }
  template <class Ok>
  void number(std::string_view key, double& x, std::string_view /*allowed*/, Ok /*ok*/) {
    out_[std::string(key)] = x;
  }
  void number(std::string_view key, double& x, const Range& /*r*/) { out_[std::string(key)] = x; }
  template <class Int>
  void integer(std::string_view key, Int& x, Int /*lo*/, std::string_view /*allowed*/) {
    out_[std::string(key)] = x;
  }
  void boolean(std::string_view key, bool& b) { out_[std::string(key)] = b; }
  void choice(std::string_view key, std::string& s, Choices /*choices*/) {
    out_[std::string(key)] = s;
  }
  void text(std::string_view key, std::string& s, std::string_view /*allowed*/) {
    out_[std::string(key)] = s;
  }

 private:
  json out_ = json::object();
};

// ---- Section descriptions (one per struct of run_spec.h, keys = field names) ----

template <class V>
void visit_model(V& v, ModelParams& m) {
  v.number("phi", m.phi, Range{0, true, 0.9, true});
  v.number("epsilon", m.epsilon, Range{0, true, 1, false});
  v.number("L", m.L, positive());
  // Only the two exponents the force law is specialised for at compile time (DESIGN 2.1).
  v.number("exponent", m.exponent, "0.5 or 1.5", [](double a) { return a == 0.5 || a == 1.5; });
  v.number("C", m.C, positive());
  v.number("radius_ratio", m.radius_ratio, Range{1, false, 3, false});
  v.boolean("capillary", m.capillary);
}

template <class V>
void visit_numerics(V& v, NumericsParams& n) {
  v.choice("integrator", n.integrator, kIntegrators);
  v.number("dt", n.dt, Range{0, false, 0.1, true});
  v.number("skin", n.skin, Range{0, true, 2, true});
  v.boolean("check_neighbours", n.check_neighbours);
}

template <class V>
void visit_guards(V& v, GuardParams& g) {
  v.number("max_overlap", g.max_overlap, positive());
  v.number("max_kinetic_per_disk", g.max_kinetic_per_disk, positive());
  v.number("max_energy_error", g.max_energy_error, positive());
}

template <class V>
void visit_preparation(V& v, PreparationParams& p) {
  v.choice("protocol", p.protocol, kProtocols);
  v.template integer<std::uint64_t>("seed", p.seed, 0, "integer >= 0");
  v.number("drag", p.drag, positive());
  v.number("initial_scale", p.initial_scale, Range{0, true, 1, false});
  v.number("inflation_time", p.inflation_time, positive());
  v.number("relax_max_overlap", p.relax_max_overlap, positive());
  v.number("relax_max_kinetic", p.relax_max_kinetic, positive());
  v.number("relax_max_time", p.relax_max_time, positive());
  v.number("temper_time", p.temper_time, non_negative());
  v.text("snapshot_file", p.snapshot_file, "string (path of an H5MD run.h5)");
  v.template integer<std::int64_t>("snapshot_frame", p.snapshot_frame, -1,
                                   "integer >= -1 (-1 = last frame)");
}

// Only the keys of the stage's own kind, so that e.g. a `hold` in a fixed stage is an error
// instead of being silently ignored.
template <class V>
void visit_stage(V& v, ForcingStage& s) {
  v.choice("schedule", s.schedule, kStageKinds);
  if (s.schedule == "fixed") {
    v.number("F_e", s.F_e, non_negative());
    v.number("duration", s.duration, positive());
    v.boolean("early_stop", s.early_stop);
    v.number("arrested_time", s.arrested_time, positive());
  } else if (s.schedule == "ramp") {
    v.number("start", s.start, non_negative());
    v.number("stop", s.stop, non_negative());
    v.number("step", s.step, positive());
    v.number("hold", s.hold, positive());
    v.number("initial_hold", s.initial_hold, non_negative());
    v.boolean("stop_at_transition", s.stop_at_transition);
  } else {  // quench
    v.number("duration", s.duration, positive());
    v.number("drag", s.drag, positive());
    v.number("F_e", s.F_e, non_negative());
  }
}

template <class V>
void visit_forcing_thresholds(V& v, ForcingParams& f) {
  v.number("arrest_rupture_rate", f.arrest_rupture_rate, positive());
  v.number("arrest_dvy", f.arrest_dvy, positive());
}

template <class V>
void visit_output(V& v, OutputParams& o) {
  v.number("series_every", o.series_every, positive());
  v.number("bin_width", o.bin_width, positive());
  v.number("sample_every", o.sample_every, positive());
  v.number("snapshot_every", o.snapshot_every, non_negative());
}

template <class V>
void visit_checkpoint(V& v, CheckpointParams& c) {
  v.number("every_seconds", c.every_seconds, positive());
}

// ---- Checks across fields (parser only) ----

void check_stage(const ForcingStage& s, const Reader& r) {
  if (s.schedule != "ramp") return;
  if (s.start == s.stop) {
    fail(r.key_path("stop"), "must differ from start", s.stop,
         fmt::format("stop != start = {}", s.start));
  }
  // A hair of slack: start 0.02, stop 0.004, step 0.016 is one step even though the
  // difference of the two doubles is not exactly the double nearest 0.016.
  const double span = std::abs(s.start - s.stop);
  if (s.step > span * (1 + 1e-12)) {
    fail(r.key_path("step"), "out of range", s.step,
         fmt::format("0 < step <= |start - stop| = {}", span));
  }
}

void check_preparation(const PreparationParams& p) {
  if (p.protocol == "snapshot" && p.snapshot_file.empty()) {
    fail("preparation.snapshot_file", "missing", nullptr,
         "non-empty path when protocol is \"snapshot\"");
  }
  if (p.protocol != "snapshot" && !p.snapshot_file.empty()) {
    const json v = p.snapshot_file;
    fail("preparation.snapshot_file", "only allowed with protocol \"snapshot\"", &v,
         "\"\" for protocol " + p.protocol);
  }
}

void check_output(const OutputParams& o) {
  if (o.sample_every > o.series_every) {
    fail("output.sample_every", "out of range", o.sample_every,
         fmt::format("0 < sample_every <= series_every = {}", o.series_every));
  }
}

// Relations between sections: the neighbour cutoff must fit the periodic box (no disk may see
// two images of a neighbour), and there must be at least two column bins for Delta v_y.
void check_cross(const RunSpec& s) {
  const double r_large = s.model.radius_ratio / (1 + s.model.radius_ratio);
  const double cutoff = 2 * r_large + s.model.epsilon + s.numerics.skin;
  if (s.model.L < 3 * cutoff) {
    fail("model.L", "L too small for the neighbour cutoff", s.model.L,
         fmt::format("L >= 3 * (2 R_l + epsilon + numerics.skin) = {:.6g}", 3 * cutoff));
  }
  if (s.model.L < 2 * s.output.bin_width) {
    fail("output.bin_width", "too wide for the box", s.output.bin_width,
         fmt::format("0 < bin_width <= model.L / 2 = {}", s.model.L / 2));
  }
}

// ---- Sections with a non-trivial layout ----

// `schedule` is either one stage kind (stage fields sit in the forcing object) or an array of
// stage objects run in order.
void read_forcing(Reader& r, ForcingParams& f) {
  f.stages.clear();
  const json* sched = r.peek("schedule");
  if (sched != nullptr && sched->is_array()) {
    r.take("schedule");
    const std::string path = r.key_path("schedule");
    if (sched->empty()) fail(path, "empty", sched, "a non-empty array of stage objects");
    for (std::size_t i = 0; i < sched->size(); ++i) {
      Reader sr((*sched)[i], fmt::format("{}[{}]", path, i));
      ForcingStage stage;
      visit_stage(sr, stage);
      sr.finish();
      check_stage(stage, sr);
      f.stages.push_back(stage);
    }
  } else if (sched == nullptr || sched->is_string()) {
    ForcingStage stage;
    visit_stage(r, stage);
    check_stage(stage, r);
    f.stages.push_back(stage);
  } else {
    fail(r.key_path("schedule"), "wrong type", sched,
         "fixed, ramp, quench or an array of stage objects");
  }
  visit_forcing_thresholds(r, f);
  r.finish();
}

template <class Visit, class Section>
void read_section(Reader& top, std::string_view key, Section& section, Visit visit) {
  if (const json* v = top.take(key)) {
    Reader r(*v, std::string(key));
    visit(r, section);
    r.finish();
  }
}

template <class Visit, class Section>
void write_section(json& out, std::string_view key, Section section, Visit visit) {
  Writer w;
  visit(w, section);
  out[std::string(key)] = std::move(w.out());
}

}  // namespace

RunSpec spec_from_json(const json& j) {
  RunSpec spec;
  Reader top(j, "");
  // First, so that a spec written for another version fails on that and not on a field.
  std::int64_t version = kSpecVersion;
  top.integer<std::int64_t>("spec_version", version, std::numeric_limits<std::int64_t>::min(),
                            std::to_string(kSpecVersion));
  if (version != kSpecVersion) {
    const json v = version;
    fail("spec_version", "unsupported spec version", &v, std::to_string(kSpecVersion));
  }
  read_section(top, "model", spec.model, [](auto& v, auto& s) { visit_model(v, s); });
  read_section(top, "numerics", spec.numerics, [](auto& v, auto& s) { visit_numerics(v, s); });
  read_section(top, "guards", spec.guards, [](auto& v, auto& s) { visit_guards(v, s); });
  read_section(top, "preparation", spec.preparation,
               [](auto& v, auto& s) { visit_preparation(v, s); });
  if (const json* f = top.take("forcing")) {
    Reader r(*f, "forcing");
    read_forcing(r, spec.forcing);
  } else {
    spec.forcing.stages = {ForcingStage{}};  // DESIGN 9: one default ramp
  }
  read_section(top, "output", spec.output, [](auto& v, auto& s) { visit_output(v, s); });
  read_section(top, "checkpoint", spec.checkpoint,
               [](auto& v, auto& s) { visit_checkpoint(v, s); });
  top.finish();
  check_preparation(spec.preparation);
  check_output(spec.output);
  check_cross(spec);
  return spec;
}

RunSpec spec_from_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw SpecError(fmt::format("spec: cannot read \"{}\": is a directory", path));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw SpecError(fmt::format("spec: cannot read \"{}\": {}", path, std::strerror(errno)));
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw SpecError(fmt::format("spec: cannot read \"{}\": read error", path));
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw SpecError(fmt::format("spec: \"{}\" is not valid JSON: {}", path, e.what()));
  }
  return spec_from_json(j);
}

json spec_to_json(const RunSpec& spec_in) {
  RunSpec spec = spec_in;  // the visitors take non-const references (shared with Reader)
  json j = json::object();
  j["spec_version"] = kSpecVersion;
  write_section(j, "model", spec.model, [](auto& v, auto& s) { visit_model(v, s); });
  write_section(j, "numerics", spec.numerics, [](auto& v, auto& s) { visit_numerics(v, s); });
  write_section(j, "guards", spec.guards, [](auto& v, auto& s) { visit_guards(v, s); });
  write_section(j, "preparation", spec.preparation,
                [](auto& v, auto& s) { visit_preparation(v, s); });
  // A default-constructed RunSpec has no stages; a parsed one always has at least one, and an
  // absent forcing object means one default ramp, so write that for the two to agree.
  if (spec.forcing.stages.empty()) spec.forcing.stages = {ForcingStage{}};
  Writer forcing;
  visit_forcing_thresholds(forcing, spec.forcing);
  json stages = json::array();
  for (ForcingStage& stage : spec.forcing.stages) {
    Writer w;
    visit_stage(w, stage);
    stages.push_back(std::move(w.out()));
  }
  forcing.out()["schedule"] = std::move(stages);
  j["forcing"] = std::move(forcing.out());
  write_section(j, "output", spec.output, [](auto& v, auto& s) { visit_output(v, s); });
  write_section(j, "checkpoint", spec.checkpoint, [](auto& v, auto& s) { visit_checkpoint(v, s); });
  return j;
}

std::string canonical_spec_string(const RunSpec& spec) {
  // nlohmann keeps object keys sorted and prints doubles shortest-round-trip, locale-free.
  return spec_to_json(spec).dump();
}

std::uint64_t spec_hash(const RunSpec& spec) { return fnv1a(canonical_spec_string(spec)); }

std::string spec_hash_hex(const RunSpec& spec) { return fmt::format("{:016x}", spec_hash(spec)); }

}  // namespace wetsim
