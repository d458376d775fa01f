// What launch runs first of an adaptive study (a bisection's round 0, the design's first
// packings), for `launch --dry-run`: the study is registered in a scratch store of its own and
// its plan advanced once, exactly as launch does, so the dry run lists the very runs (ids,
// seeds, forces) that launch would start; the scratch store is removed after. Nothing is
// written to the study's store.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "study/study.h"

namespace wetsweep {

struct FirstRoundTrial {
  std::string run_id;
  std::string point_json;
  std::int64_t seed = 0;
  double F_e = 0;
};

// `workers`: as launch would use (the bisection's default width follows it).
std::vector<FirstRoundTrial> first_round(const Study& study, const std::string& wetsim,
                                         int workers);

}  // namespace wetsweep
