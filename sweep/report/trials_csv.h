// The trials file of `results --trials` and `wetsweep estimate`: one protocol-I trial per row,
//   point,seed,F_e,length,arrested,arrest_time
// point the state point's axis values as JSON (quoted, "" for a quote), arrested 0 or 1,
// arrest_time in tau (empty when it did not arrest). Trials from several studies or stores of
// one state point pool into one threshold model (docs/estimating_Fs.md).
#pragma once

#include <istream>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimate/threshold_trials.h"

namespace wetsweep {

inline constexpr const char* kTrialsCsvHeader = "point,seed,F_e,length,arrested,arrest_time";

// A malformed trials file: the message names the file, the line and the field.
struct TrialsCsvError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void write_trials_csv(const std::map<std::string, std::vector<ThresholdTrial>>& by_point,
                      std::ostream& out);

// Appends the file's trials to by_point; `name` is the file's name for the messages.
void read_trials_csv(std::istream& in, const std::string& name,
                     std::map<std::string, std::vector<ThresholdTrial>>& by_point);

}  // namespace wetsweep
