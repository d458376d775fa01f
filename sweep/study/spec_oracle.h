// The driver asks wetsim, never a copy of its rules, what a spec means: expanded specs go
// through `wetsim spec --batch`, which returns each one's canonical form, run id, disk count,
// planned steps, threads, state point, seed and stage kinds (contract/spec_answer.h), or the
// validation error, which is then reported at the study path (axis entry or base field) that
// produced it. The driver reads no key of a spec itself.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "contract/spec_answer.h"
#include "state_point.h"
#include "study/study.h"

namespace wetsweep {

struct PlannedRun {
  std::string run_id;
  std::string canonical_text;  // the canonical spec (what the store keeps and wetsim runs)
  nlohmann::json canonical() const { return nlohmann::json::parse(canonical_text); }
  nlohmann::json point;
  int n_disks = 0;
  std::uint64_t planned_steps = 0;
  double dt = 0;
  double cost = 0;                             // N x planned steps: what the scheduler sorts by
  int threads = 1;                             // cores it occupies
  std::uint64_t seed = 0;                      // of its preparation
  std::vector<wetcontract::StageAnswer> stages;  // its forcing stages, in order
  wetstore::StatePoint state_point;            // the canonical spec's model
  std::optional<BisectionSettings> bisection;  // a bisection template's own settings
};

// All runs of a study, deduplicated by id, in expansion order. Throws StudyError. For an
// "F_s_bisection" study these are the chains' templates (forcing: a fixed force at
// bisection.low); the planner derives the trials from them.
std::vector<PlannedRun> plan_runs(const Study& study, const std::string& wetsim);

// Specs made by a planner (trials, branches): canonical form, id and cost from wetsim, in
// order, not deduplicated. A spec wetsim refuses throws StudyError "<context>: <error>".
std::vector<PlannedRun> plan_specs(const std::vector<nlohmann::json>& specs,
                                   const std::vector<nlohmann::json>& points,
                                   const std::string& wetsim, const std::string& context);

// Where a trial's force and length sit in a spec is known here and nowhere else: the user form
// a study's template is written in (trial_forcing) and wetsim's canonical form a planned trial
// is made from (trial_spec). The plans ask for a trial by force and length only.
//
// The forcing of one bisection trial at F_e, keeping the base's arrest thresholds.
nlohmann::json trial_forcing(const BisectionSettings& b, const nlohmann::json& base_forcing,
                             double F_e);
// A trial of `trial_template` (a bisection or design template: its canonical spec has one fixed
// stage) at force F_e and, if given, another length (tau). Throws StudyError if the template
// is not one fixed stage.
nlohmann::json trial_spec(const PlannedRun& trial_template, double F_e,
                          std::optional<double> duration = std::nullopt);

// wetsim beside this executable (build/sweep/../sim/wetsim), or on PATH.
std::string find_wetsim(const std::string& override_path);

}  // namespace wetsweep
