// Run specification <-> JSON (docs/architecture.md, "The worker contract").
//
// Each section is described once, by a `visit_*` template that lists its keys with their rules.
// The same description is walked by a Reader (validates and fills a struct) and by a Writer
// (emits the canonical JSON), so the writer can never emit a key the reader rejects or forget
// one it accepts (both in json_fields.h). Checks that relate several fields live in the `check_*`
// functions, which only the parser runs.
#include "spec/spec_json.h"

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
#include <string_view>
#include <type_traits>
#include <utility>

#include "contract/fnv_hash.h"
#include "contract/json_depth.h"
#include "model/model_constants.h"
#include "model/time_step.h"
#include "spec/json_fields.h"
#include "spec/schema_writer.h"
#include "spec/variants.h"

namespace wetsim {

using wetcontract::fnv1a;
namespace {

using nlohmann::json;

constexpr std::array<std::string_view, 3> kProtocols{"I", "II", "snapshot"};
constexpr std::array<std::string_view, 3> kStageKinds{"fixed", "ramp", "quench"};

// ---- Section descriptions (one per struct of run_spec.h, keys = field names) ----

// Units (docs/reference/run_spec.md): lengths in R_s + R_l = 1 (the mean disk diameter),
// forces in F_c = 1 (the capillary force), energies in F_c (R_s + R_l), time in tau.
constexpr std::string_view kLength = "R_s + R_l", kForce = "F_c", kTime = "tau";

template <class V>
void visit_model(V& v, ModelParams& m) {
  v.number("phi", m.phi, Range{0, true, 0.9, true}, {"Target area fraction of the disks."});
  v.number("epsilon", m.epsilon, Range{0, true, 1, false},
           {"Rupture energy eps = F_c s_c of a capillary bridge (Eq. 1); since F_c = 1 it is "
            "also the rupture distance s_c.",
            "F_c (R_s + R_l)"});
  v.number("L", m.L, positive(),
           {"Side of the periodic square box, and the wavelength of the cosine force.", kLength});
  // Only the exponents the force law is specialised for at compile time
  // (model/repulsion_law.h).
  v.number_of("exponent", m.exponent, kRepulsionExponents,
              {"Repulsion exponent a of Eq. (2a): 0.5 (the paper's soft law) or 1.5 (Hertz)."});
  v.number("C", m.C, positive(), {"Hardness C of the repulsion, Eq. (2b)."});
  v.number("radius_ratio", m.radius_ratio, Range{1, false, 3, false},
           {"R_l / R_s of the bidisperse 50:50 mixture, with R_s + R_l = 1."});
  v.boolean("capillary", m.capillary,
            {"Capillary bridges on; false: a repulsion-only (dry) packing."});
}

template <class V>
void visit_numerics(V& v, NumericsParams& n) {
  v.choice("integrator", n.integrator, kIntegratorNames,
           {"Time integrator: velocity Verlet (kick-drift-kick) or Gear's fifth-order "
            "predictor-corrector."});
  v.number("dt", n.dt, Range{0, false, 0.1, true},
           {"Time step; 0 derives it from the stiffest contact (model/time_step.h).", kTime});
  v.number("skin", n.skin, Range{0, true, 2, true},
           {"Verlet-list skin beyond R_i + R_j + s_c.", kLength});
  v.boolean("check_neighbours", n.check_neighbours,
            {"Compare the neighbour list against an O(N^2) search every step (slow; for "
             "testing)."});
  // Written only when != 1, so that every serial spec keeps the canonical form (and run id)
  // it had before the field existed.
  if (!std::is_same_v<V, Writer> || n.threads != 1) {
    v.template integer<int>("threads", n.threads, 1, "integer >= 1",
                            {"OpenMP threads for one run (at most 256). The pair forces of each "
                             "part are summed in part order, so the bits depend on it: part of "
                             "the run id when not 1."});
  }
  // Written resolved, so a spec read back means the same dynamics whatever the defaults.
  if constexpr (std::is_same_v<V, Writer>) {
    std::string timing = bridge_event_timing(n);
    v.choice("bridge_events", timing, kBridgeEventTimings);
  } else {
    v.choice("bridge_events", n.bridge_events, kBridgeEventTimings,
             {"When a bridge forms or ruptures inside a step: exact (the instant found, so a "
              "rupture dissipates eps exactly; verlet only) or step (booked at the step's end). "
              "Default: exact with verlet, step with gear5."});
  }
  // Written only when not "half", like threads: specs of the half loop keep their run ids.
  if (!std::is_same_v<V, Writer> || n.pair_kernel != "half") {
    v.choice("pair_kernel", n.pair_kernel, kPairKernelNames,
             {"Pair loop: half (each pair once) or full (each pair in both rows, SIMD lanes). "
              "Same forces to rounding; the bits differ, so part of the run id when not half."});
  }
}

template <class V>
void visit_guards(V& v, GuardParams& g) {
  v.number("max_overlap", g.max_overlap, positive(),
           {"Stop (exit 3) when an overlap exceeds this fraction of R_i + R_j."});
  v.number("max_kinetic_per_disk", g.max_kinetic_per_disk, positive(),
           {"Stop (exit 3) when the kinetic energy per disk, relative to the centre of mass, "
            "exceeds this.",
            "F_c (R_s + R_l)"});
  v.number("max_energy_error", g.max_energy_error, positive(),
           {"Stop (exit 3) when |energy balance residual| / (energy through the system + N eps) "
            "exceeds this."});
}

template <class V>
void visit_preparation(V& v, PreparationParams& p) {
  v.choice("protocol", p.protocol, kProtocols,
           {"Preparation: I (inflate with drag, no bridges, relax), II (I, then temper with "
            "bridges and drag), snapshot (start from a frame of another run)."});
  v.template integer<std::uint64_t>("seed", p.seed, 0, "integer >= 0",
                                    {"Seed of the initial positions (and of velocity_noise)."});
  v.number("drag", p.drag, positive(),
           {"Drag b of Eq. (5) during inflation, relaxation and tempering.", "1 / tau"});
  v.number("initial_scale", p.initial_scale, Range{0, true, 1, false},
           {"The radii start at this fraction of their final value."});
  v.number("inflation_time", p.inflation_time, positive(),
           {"Time to grow the radii to their final value.", kTime});
  v.number("relax_max_overlap", p.relax_max_overlap, positive(),
           {"Relaxation ends once the largest overlap / (R_i + R_j) is below this ..."});
  v.number("relax_max_kinetic", p.relax_max_kinetic, positive(),
           {"... and the kinetic energy per disk is below this.", "F_c (R_s + R_l)"});
  v.number("relax_max_time", p.relax_max_time, positive(),
           {"Relaxation gives up (error) after this long.", kTime});
  v.number("temper_time", p.temper_time, non_negative(),
           {"Protocol II: time tempered with bridges and drag on.", kTime});
  v.text("snapshot_file", p.snapshot_file, "string (path of an H5MD run.h5)",
         {"Protocol snapshot: the run.h5 to start from (relative to the run folder)."});
  v.template integer<std::int64_t>("snapshot_frame", p.snapshot_frame, -1,
                                   "integer >= -1 (-1 = last frame)",
                                   {"Protocol snapshot: the frame index; -1 is the last."});
  // Written only where it means something, so that the canonical form (and the run id) of
  // every spec of another protocol is what it was before the field existed.
  if (!std::is_same_v<V, Writer> || p.protocol == "snapshot") {
    v.number("velocity_noise", p.velocity_noise, non_negative(),
             {"Protocol snapshot: Gaussian velocities of this standard deviation per component "
              "(net momentum removed) added to the stored ones, drawn from seed; 0 keeps them "
              "exactly.",
              "(R_s + R_l) / tau"});
  }
}

// Only the keys of the stage's own kind, so that e.g. a `hold` in a fixed stage is an error
// instead of being silently ignored.
template <class V>
void visit_stage(V& v, ForcingStage& s) {
  v.choice("schedule", s.schedule, kStageKinds,
           {"The stage's kind: fixed (one force), ramp (steps of force) or quench (drag on)."});
  if (s.schedule == "fixed") {
    v.number("F_e", s.F_e, non_negative(),
             {"Amplitude of the body force F_e cos(2 pi x / L) in y.", kForce});
    v.number("duration", s.duration, positive(), {"Length of the stage.", kTime});
    v.boolean("early_stop", s.early_stop,
              {"End the stage once arrested over the last arrested_time."});
    v.number("arrested_time", s.arrested_time, positive(),
             {"Early stop: the window over which the rupture rate per disk stays below "
              "forcing.arrest_rupture_rate_per_disk and |<Delta v_y>| below forcing.arrest_dvy.",
              kTime});
  } else if (s.schedule == "ramp") {
    v.number("start", s.start, non_negative(), {"First force of the ramp.", kForce});
    v.number("stop", s.stop, non_negative(),
             {"Last force (a ramp down when stop < start, up when stop > start).", kForce});
    v.number("step", s.step, positive(), {"Force step, at most |start - stop|.", kForce});
    v.number("hold", s.hold, positive(), {"Time at each force.", kTime});
    v.number("initial_hold", s.initial_hold, non_negative(),
             {"Extra time at the first force.", kTime});
    v.boolean("stop_at_transition", s.stop_at_transition,
              {"End the ramp at the first step that changes state."});
  } else {  // quench
    v.number("duration", s.duration, positive(), {"Length of the stage.", kTime});
    v.number("drag", s.drag, positive(), {"Drag b during the quench.", "1 / tau"});
    v.number("F_e", s.F_e, non_negative(), {"Force amplitude during the quench.", kForce});
  }
}

template <class V>
void visit_forcing_thresholds(V& v, ForcingParams& f) {
  v.number("arrest_rupture_rate_per_disk", f.arrest_rupture_rate_per_disk, positive(),
           {"Arrested: fewer bridge ruptures per disk per tau than this (1/280 is one per tau "
            "in the 280 disks of phi 0.7, L 18) ...",
            "1 / tau"});
  v.number("arrest_dvy", f.arrest_dvy, positive(),
           {"... and |<Delta v_y>| below this, over a step's second half.", "(R_s + R_l) / tau"});
}

template <class V>
void visit_output(V& v, OutputParams& o) {
  v.number("series_every", o.series_every, positive(), {"Time between time-series rows.", kTime});
  v.number(
      "bin_width", o.bin_width, positive(),
      {"Width of the column bins of the profiles (rounded so an even number fits L).", kLength});
  v.number("sample_every", o.sample_every, positive(),
           {"Time between samples of the bins (at most series_every).", kTime});
  v.number("snapshot_every", o.snapshot_every, non_negative(),
           {"Time between extra snapshots; 0: only at the ends of steps.", kTime});
}

template <class V>
void visit_checkpoint(V& v, CheckpointParams& c) {
  v.number("every_seconds", c.every_seconds, positive(),
           {"Wall-clock time between checkpoints.", "s"});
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
  if (p.protocol != "snapshot" && p.velocity_noise != 0) {
    fail("preparation.velocity_noise", "only allowed with protocol \"snapshot\"", p.velocity_noise,
         "0 for protocol " + p.protocol);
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
  const double cutoff = ModelConstants(s.model, s.numerics.skin).list_cutoff;
  if (s.model.L < 3 * cutoff) {
    fail("model.L", "L too small for the neighbour cutoff", s.model.L,
         fmt::format("L >= 3 * (2 R_l + epsilon + numerics.skin) = {:.6g}", 3 * cutoff));
  }
  if (const IntegratorVariant* integrator = find_integrator(s.numerics.integrator);
      integrator && !integrator->exact_bridge_events &&
      bridge_event_timing(s.numerics) == "exact") {
    const json v = s.numerics.bridge_events;
    fail("numerics.bridge_events", "exact bridge events are built for verlet's kick-drift-kick", &v,
         fmt::format("\"step\" with integrator {} (or leave it out)", integrator->name));
  }
  if (s.numerics.threads > 256) {
    fail("numerics.threads", "out of range", s.numerics.threads, "integer 1 .. 256");
  }
  if (s.model.capillary && s.numerics.skin < minimum_skin(s)) {
    fail("numerics.skin", "too small: a live bridge could leave the neighbour list in one step",
         s.numerics.skin,
         fmt::format("skin >= {:.3g} = 3 dt, the gap a bridged pair at relative speed 3 "
                     "opens in one step",
                     minimum_skin(s)));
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
  // The whole-system rate of spec version 1 meant something else at every L: refuse it by
  // name rather than as an unknown key, so that an old spec says what to write instead.
  if (const json* old = r.peek("arrest_rupture_rate")) {
    fail(r.key_path("arrest_rupture_rate"),
         "replaced by forcing.arrest_rupture_rate_per_disk (ruptures per disk per tau; the old "
         "key counted the whole system, 1 per tau = 1/280 per disk at phi 0.7, L 18)",
         old, "forcing.arrest_rupture_rate_per_disk, e.g. 0.00357142857");
  }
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
    fail("spec_version",
         version == 1   ? "spec version 1 is no longer run: version 2 counts the arrest test per "
                          "disk (forcing.arrest_rupture_rate_per_disk replaces "
                          "forcing.arrest_rupture_rate) and early-stops over a sliding window"
         : version == 2 ? "spec version 2 is no longer run: version 3 places bridge events inside "
                          "the step (numerics.bridge_events, exact with verlet), which changes "
                          "every trajectory; finish a version 2 run with the wetsim that began it"
                        : "unsupported spec version",
         &v, std::to_string(kSpecVersion));
  }
  read_section(top, "model", spec.model, [](auto& v, auto& s) { visit_model(v, s); });
  read_section(top, "numerics", spec.numerics, [](auto& v, auto& s) { visit_numerics(v, s); });
  // Resolved as the writer writes it, so a spec read back equals the one written.
  spec.numerics.bridge_events = bridge_event_timing(spec.numerics);
  read_section(top, "guards", spec.guards, [](auto& v, auto& s) { visit_guards(v, s); });
  read_section(top, "preparation", spec.preparation,
               [](auto& v, auto& s) { visit_preparation(v, s); });
  if (const json* f = top.take("forcing")) {
    Reader r(*f, "forcing");
    read_forcing(r, spec.forcing);
  } else {
    spec.forcing.stages = {ForcingStage{}};  // no schedule given: one default ramp
  }
  read_section(top, "output", spec.output, [](auto& v, auto& s) { visit_output(v, s); });
  read_section(top, "checkpoint", spec.checkpoint,
               [](auto& v, auto& s) { visit_checkpoint(v, s); });
  // An editor's pointer to the schema (spec_schema()); not part of the spec or its run id.
  if (const json* schema = top.take("$schema"); schema && !schema->is_string()) {
    fail("$schema", "wrong type", schema, "a string (the schema's path or URI)");
  }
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
  if (wetcontract::json_nesting_depth(text) > wetcontract::kMaxJsonDepth) {
    throw SpecError(fmt::format("spec: \"{}\" nests arrays and objects more than {} deep", path,
                                wetcontract::kMaxJsonDepth));
  }
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // The parser quotes what it last read, which may be the whole (huge) line: cut it short.
    throw SpecError(fmt::format("spec: \"{}\" is not valid JSON: {:.200}", path, e.what()));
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

namespace {

template <class Visit, class Section>
json section_schema(Section section, Visit visit, std::string_view description) {
  SchemaWriter w;
  visit(w, section);
  return w.object(description);
}

// One stage kind's keys; `schedule` is that kind (required unless it is the default, ramp).
json stage_schema(std::string_view kind, const json& extra_properties = json::object()) {
  ForcingStage stage;
  stage.schedule = std::string(kind);
  SchemaWriter w;
  visit_stage(w, stage);
  json o = w.object(fmt::format("A {} stage.", kind));
  o["properties"]["schedule"]["const"] = std::string(kind);
  o["properties"]["schedule"].erase("enum");
  json required = json::array();
  for (const json& r : o.value("required", json::array())) required.push_back(r);
  if (kind != ForcingStage{}.schedule) required.push_back("schedule");
  for (auto& [k, v] : extra_properties.items()) o["properties"][k] = v;
  if (required.empty()) {
    o.erase("required");
  } else {
    o["required"] = required;
  }
  return o;
}

}  // namespace

json spec_schema() {
  const RunSpec d;  // the defaults
  json props = json::object();
  props["$schema"] = {{"type", "string"},
                      {"description",
                       "The schema this file follows, for editors; not part of the spec or its "
                       "run id."}};
  props["spec_version"] = {{"const", kSpecVersion},
                           {"default", kSpecVersion},
                           {"description",
                            "The meaning of the fields; a spec of another version is refused "
                            "with what changed."}};
  props["model"] = section_schema(
      d.model, [](auto& v, auto& s) { visit_model(v, s); }, "The physical model.");
  props["numerics"] = section_schema(
      d.numerics, [](auto& v, auto& s) { visit_numerics(v, s); }, "How it is integrated.");
  props["guards"] = section_schema(
      d.guards, [](auto& v, auto& s) { visit_guards(v, s); },
      "Limits beyond which a run stops as numerically wrong (exit 3).");
  props["preparation"] = section_schema(
      d.preparation, [](auto& v, auto& s) { visit_preparation(v, s); },
      "How the packing is made before the forcing.");
  // forcing: thresholds beside either one stage's keys inline or an array of stages.
  ForcingParams f = d.forcing;
  SchemaWriter thresholds;
  visit_forcing_thresholds(thresholds, f);
  json stages = json::array();
  for (std::string_view kind : kStageKinds) stages.push_back(stage_schema(kind));
  json array_form = {{"type", "object"},
                     {"description", "Stages run in order."},
                     {"properties", thresholds.properties()},
                     {"required", {"schedule"}},
                     {"additionalProperties", false}};
  array_form["properties"]["schedule"] = {{"type", "array"},
                                          {"minItems", 1},
                                          {"description", "The stages, run in order."},
                                          {"items", {{"oneOf", stages}}}};
  json forms = json::array({array_form});
  for (std::string_view kind : kStageKinds) {
    forms.push_back(stage_schema(kind, thresholds.properties()));
    forms.back()["description"] = fmt::format("One {} stage, its keys inline.", kind);
  }
  props["forcing"] = {{"description",
                       "The body force's schedule: one stage's keys inline (schedule a kind; "
                       "absent: a ramp) or schedule an array of stages, beside the arrest "
                       "thresholds."},
                      {"oneOf", forms}};
  props["output"] = section_schema(
      d.output, [](auto& v, auto& s) { visit_output(v, s); },
      "What run.h5 records, and how often.");
  props["checkpoint"] = section_schema(
      d.checkpoint, [](auto& v, auto& s) { visit_checkpoint(v, s); }, "Checkpoints.");
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"$id", "run_spec.schema.json"},
          {"title", fmt::format("wetsim run spec, version {}", kSpecVersion)},
          {"description",
           "One run of wetsim. Every key is optional and has the default shown unless marked "
           "required. Units: lengths in R_s + R_l = 1, forces in F_c = 1, time in tau. wetsim "
           "also checks relations between fields that a schema cannot (a ramp's step against "
           "its span, L against the neighbour cutoff, ...): `wetsim spec FILE` is the judge."},
          {"type", "object"},
          {"properties", props},
          {"additionalProperties", false}};
}

std::string canonical_spec_string(const RunSpec& spec) {
  // nlohmann keeps object keys sorted and prints doubles shortest-round-trip, locale-free.
  return spec_to_json(spec).dump();
}

std::uint64_t spec_hash(const RunSpec& spec) { return fnv1a(canonical_spec_string(spec)); }

std::string spec_hash_hex(const RunSpec& spec) { return fmt::format("{:016x}", spec_hash(spec)); }

}  // namespace wetsim
