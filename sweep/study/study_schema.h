// The JSON Schema (draft 2020-12) of a study definition, for `wetsweep schema`: the settings
// sections walked from the same visit_* descriptions as the reader (study_fields.h), the
// measurement, figure and Slurm forms from the constants the reader checks against, "base" by
// reference to the run spec's schema beside it (`wetsim spec --schema`, run_spec.schema.json in
// docs/reference). What
// needs several keys at once (a bracket's high above its low, the product of the axes, a
// spec's values) the reader judges, and wetsim judges every expanded spec.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace wetsweep {

nlohmann::json study_schema();

}  // namespace wetsweep
