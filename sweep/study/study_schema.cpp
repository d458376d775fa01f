#include "study/study_schema.h"

#include "study/slurm_options.h"
#include "study/study.h"
#include "study/study_fields.h"

namespace wetsweep {

using nlohmann::json;

namespace {

json enum_of(const auto& names) {
  json out = json::array();
  for (std::string_view n : names) out.push_back(std::string(n));
  return out;
}

// An axis: a list of values, or an inclusive range.
json axis_values() {
  return {
      {"description",
       "A list of values, or an inclusive range {\"from\", \"to\", \"step\" (default 1)} of "
       "at most 100000 numbers."},
      {"oneOf", json::array({{{"type", "array"},
                              {"minItems", 1},
                              {"items", {{"type", json::array({"number", "string", "boolean"})}}}},
                             {{"type", "object"},
                              {"properties",
                               {{"from", {{"type", "number"}}},
                                {"to", {{"type", "number"}}},
                                {"step", {{"type", "number"}, {"exclusiveMinimum", 0}}}}},
                              {"required", json::array({"from", "to"})},
                              {"additionalProperties", false}}})}};
}

json slurm_schema() {
  const SlurmOptions d;
  const auto name = [](const char* what) {
    return json{{"type", "string"},
                {"pattern", kSlurmNamePattern},
                {"description", std::string(what) + " (letters, digits, '_', '.', '+', '-')."}};
  };
  json p = {
      {"partition", name("sbatch --partition; absent: the cluster's default")},
      {"account", name("sbatch --account")},
      {"qos", name("sbatch --qos")},
      {"time",
       {{"type", "string"},
        {"pattern", kSlurmTimePattern},
        {"default", d.time_limit},
        {"description", "sbatch --time per allocation: M, M:S, H:M:S, D-H, D-H:M or D-H:M:S."}}},
      {"memory",
       {{"type", "string"},
        {"pattern", kSlurmMemoryPattern},
        {"description", "sbatch --mem, such as 4G or 4000M; absent: the cluster's default."}}},
      {"signal_seconds",
       {{"type", "integer"},
        {"minimum", kSignalSecondsMin},
        {"maximum", kSignalSecondsMax},
        {"default", d.signal_seconds},
        {"unit", "s"},
        {"description",
         "The checkpoint signal this long before the time limit (below the limit)."}}},
      {"throttle",
       {{"type", "integer"},
        {"minimum", 1},
        {"maximum", kThrottleMax},
        {"default", d.throttle},
        {"description", "At most this many of the study's tasks at once."}}},
      {"extra",
       {{"type", "array"},
        {"items", {{"type", "string"}, {"pattern", kSbatchOptionPattern}}},
        {"description", "Further sbatch options, each --name or --name=value."}}},
      {"pack",
       {{"type", "object"},
        {"description",
         "Packed allocations: pilots that run many runs back to back in allocations of nodes x "
         "cpus, instead of one array task per run."},
        {"required", json::array({"cpus"})},
        {"additionalProperties", false},
        {"properties",
         {{"cpus",
           {{"type", "integer"},
            {"minimum", 1},
            {"maximum", kPackCpusMax},
            {"description", "CPUs of each pilot (one pilot per node)."}}},
          {"nodes",
           {{"type", "integer"},
            {"minimum", 1},
            {"maximum", kPackNodesMax},
            {"default", 1},
            {"description", "Nodes per allocation."}}},
          {"allocations",
           {{"type", "integer"},
            {"minimum", 1},
            {"maximum", kPackAllocationsMax},
            {"default", 1},
            {"description", "At most this many allocations queued or running at once."}}},
          {"idle_seconds",
           {{"type", "integer"},
            {"minimum", 0},
            {"maximum", 86400},
            {"default", SlurmPack{}.idle_seconds},
            {"unit", "s"},
            {"description", "How long a pilot with nothing to run waits for more work."}}},
          {"late_runs",
           {{"enum", json::array({"wait", "start"})},
            {"default", "wait"},
            {"description",
             "A run whose expected time does not fit before the warning signal: wait (leave it "
             "for the next allocation) or start (it checkpoints at the signal)."}}}}}}}};
  return {{"type", "object"},
          {"description", "How the runs are submitted on Slurm (docs/cluster.md)."},
          {"properties", p},
          {"additionalProperties", false}};
}

// "measurement M requires (or refuses) key K".
json when_measurement(const json& measurements, const json& then) {
  return {{"if",
           {{"properties", {{"measurement", {{"enum", measurements}}}}},
            {"required", json::array({"measurement"})}}},
          {"then", then}};
}

}  // namespace

json study_schema() {
  BisectionSettings bis;
  FieldSchema bisection;
  visit_bisection(bisection, bis, false);
  BisectionSettings trials;
  FieldSchema design_trials;
  visit_bisection(design_trials, trials, true);
  DesignOptions d;
  FieldSchema design;
  visit_design(design, d);
  BranchSettings br;
  FieldSchema branches;
  visit_branches(branches, br);
  json p = {
      {"$schema",
       {{"type", "string"},
        {"description", "The schema this file follows, for editors; no part of the study."}}},
      {"name",
       {{"type", "string"},
        {"minLength", 1},
        {"maxLength", kMaxStudyNameBytes},
        {"pattern", "^[^\\u0000-\\u001f\\u007f]*$"},
        {"description", "The study's name in the store (no control characters)."}}},
      {"description", {{"type", "string"}, {"description", "What the study is for."}}},
      {"measurement",
       {{"enum", enum_of(kMeasurements)},
        {"default", "F_s"},
        {"description",
         "F_s (a ramp down), F_s_F_f (down, then up), fixed (fixed-force stages), "
         "F_s_bisection, F_s_design or F_f_branches (docs/studies.md)."}}},
      {"base",
       {{"$ref", "run_spec.schema.json"},
        {"description",
         "A run spec, possibly partial (docs/reference/run_spec.md); every expanded spec is "
         "judged by wetsim. For F_s_bisection and F_s_design its forcing holds only the "
         "arrest thresholds."}}},
      {"axes",
       {{"type", "object"},
        {"description",
         "Spec fields (dotted paths, stages as forcing.schedule[i].key; or bisection.low, "
         ".high, .tolerance, .duration, .arrested_time) and their values; the study is the "
         "product of all axes and zip groups (at most 1e6 runs)."},
        {"additionalProperties", axis_values()}}},
      {"zip",
       {{"type", "array"},
        {"description", "Groups of axes whose lists have equal lengths and go together."},
        {"items",
         {{"type", "object"}, {"minProperties", 1}, {"additionalProperties", axis_values()}}}}},
      {"max_attempts",
       {{"type", "integer"},
        {"minimum", 1},
        {"default", 3},
        {"description", "Worker starts of a run before it is failed."}}},
      {"notify",
       {{"type", "string"},
        {"minLength", 1},
        {"maxLength", 4096},
        {"pattern", "^[^\\n]*$"},
        {"description",
         "A shell command run when the study finishes, a run fails or nothing ends for "
         "--notify-stall minutes, with WETSWEEP_EVENT, WETSWEEP_STUDY, WETSWEEP_RUN, "
         "WETSWEEP_MESSAGE and the counts in its environment (wetsweep --notify overrides it)."}}},
      {"figures",
       {{"type", "array"},
        {"items", {{"enum", enum_of(kFigureNames)}}},
        {"description",
         "The figures `wetsweep plot` draws; absent: those its measurement shows."}}},
      {"slurm", slurm_schema()},
      {"bisection",
       {{"description",
         "The trials: a chain per state point and seed for F_s_bisection; for F_s_design only "
         "low, high, duration and arrested_time."},
        {"oneOf", json::array({bisection.schema("F_s_bisection's chains."),
                               design_trials.schema("F_s_design's trials.")})}}},
      {"design", design.schema("F_s_design's stopping rule (docs/estimating_Fs.md).")},
      {"branches", branches.schema("F_f_branches: ramp-up branches from each parent's end.")}};
  json rules = json::array(
      {when_measurement(json::array({"F_s_bisection"}),
                        {{"required", json::array({"bisection"})},
                         {"properties", {{"bisection", bisection.schema("")}}}}),
       when_measurement(json::array({"F_s_design"}),
                        {{"required", json::array({"bisection"})},
                         {"properties", {{"bisection", design_trials.schema("")}}}}),
       when_measurement(json::array({"F_f_branches"}), {{"required", json::array({"branches"})}})});
  // Keys that belong to one measurement are refused with the others (as the reader does).
  rules.push_back({{"if", {{"required", json::array({"bisection"})}}},
                   {"then",
                    {{"properties",
                      {{"measurement", {{"enum", json::array({"F_s_bisection", "F_s_design"})}}}}},
                     {"required", json::array({"measurement"})}}}});
  rules.push_back({{"if", {{"required", json::array({"design"})}}},
                   {"then",
                    {{"properties", {{"measurement", {{"const", "F_s_design"}}}}},
                     {"required", json::array({"measurement"})}}}});
  rules.push_back({{"if", {{"required", json::array({"branches"})}}},
                   {"then",
                    {{"properties", {{"measurement", {{"const", "F_f_branches"}}}}},
                     {"required", json::array({"measurement"})}}}});
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"$id", "study.schema.json"},
          {"title", "wetsweep study"},
          {"description",
           "A study: a base run spec, axes and zipped groups over its fields, and a measurement. "
           "The reader also checks what a schema cannot (a bracket's high above its low, the "
           "product of the axes, arrested_time below duration), and wetsim judges every "
           "expanded spec: `wetsweep launch STUDY --dry-run 1` is the judge."},
          {"type", "object"},
          {"properties", p},
          {"required", json::array({"name"})},
          {"additionalProperties", false},
          {"allOf", rules}};
}

}  // namespace wetsweep
