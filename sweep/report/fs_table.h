// The one F_s table of a study, as `results` prints it and the HTML report heads with it: per
// state point, the axes in their own units in numeric order, F_s [low, high] and how the
// interval was made (the threshold model over n seeds, the bracketed t of a fallback, a hull
// that is no interval, each named), seeds, trials, T_max, sigma with its interval or
// "unresolved", the not-converged mark and Eq. (15). The rows are built once here and only
// printed by the two forms, so both show the same numbers and words.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace wetsweep {

struct FsTableRow {
  nlohmann::json point;  // the point's axes as the study names them
  double phi = 0, epsilon = 0, L = 0;
  std::string other_axes;  // the axes beyond phi, eps, L ("F_e 0.01"), "" for none
  nlohmann::json model;    // the threshold model (results --json's threshold_model); {} for none
  std::string how;         // how [low, high] was made, in words
  std::string sigma;       // "0.0012 [0.0004, 0.003]", "<= 0.002", "unresolved" or "-"
  std::string converged;   // "yes", "NOT CONVERGED" or "-" (ramp brackets have no T)
  nlohmann::json eq15;     // Eq. (15)'s F_s, null beyond phi_rcp
  std::vector<std::string> notes;  // the fallback's reason, the convergence note, w
};

// From results' points (ResultsView::points_json), sorted by phi, eps, L and the other axes.
// Empty where no point has a threshold model or a run with an F_s (a study of F_f or of fixed
// forces).
std::vector<FsTableRow> fs_table_rows(const nlohmann::json& points_json);

// The table for a terminal, then each point's notes and F_s(T), then how to read it.
void print_fs_table(const std::string& study, const std::vector<FsTableRow>& rows,
                    std::ostream& out);

// "  T 750: 0.0106 [0.0103, 0.0108]  T 1500: ..." from a model's by_T ("-" where a T has no
// estimate); "" for none.
std::string by_T_text(const nlohmann::json& model);

// sigma with its 95 % profile interval: the data may bound the spread over seeds from both
// sides, only from above (its interval reaches 0), or not at all.
std::string sigma_text(const nlohmann::json& model);

}  // namespace wetsweep
