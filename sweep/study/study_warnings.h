// What a valid study may still get wrong, said at launch and in a dry run (never refused: the
// user may mean it): a trial shorter than the default max(1000, 25 L) tau, the length at which
// the measured arrests of protocol-I packings have come (study.h, kTrialTauPerL).
#pragma once

#include <string>
#include <vector>

#include "study/study.h"

namespace wetsweep {

// One line per warning, each naming the study file, the field and the rule.
std::vector<std::string> study_warnings(const Study& study);

}  // namespace wetsweep
