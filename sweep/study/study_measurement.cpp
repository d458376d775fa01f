// Whether a study's runs measure what the study says: a spec's forcing stages against the
// measurement (a ramp down for F_s, a ramp down then up for F_s_F_f, ...). The stages are
// wetsim's answer for the canonical form, so defaults count as wetsim fills them in.
#include "contract/spec_answer.h"
#include "study/study.h"

namespace wetsweep {

std::string measurement_mismatch(const std::string& measurement,
                                 const std::vector<wetcontract::StageAnswer>& stages) {
  using namespace wetcontract;
  int first_down = -1, up_after_down = -1;
  bool only_fixed = true;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    if (stages[i].kind != kStageFixed) only_fixed = false;
    if (stages[i].kind == kStageRampDown && first_down < 0) first_down = static_cast<int>(i);
    if (stages[i].kind == kStageRampUp && first_down >= 0 && up_after_down < 0)
      up_after_down = static_cast<int>(i);
  }
  if (measurement == "F_s" && first_down < 0) {
    return "measurement \"F_s\" needs a ramp down in base.forcing";
  }
  if (measurement == "F_s_F_f" && up_after_down < 0) {
    return "measurement \"F_s_F_f\" needs a ramp down followed by a ramp up in base.forcing";
  }
  if (measurement == "F_f_branches" && first_down < 0) {
    return "measurement \"F_f_branches\" needs a ramp down in base.forcing (each run "
           "solidifies before its branches ramp up)";
  }
  if (measurement == "fixed" && !only_fixed) {
    return "measurement \"fixed\" needs fixed-force stages only in base.forcing";
  }
  return "";
}

}  // namespace wetsweep
