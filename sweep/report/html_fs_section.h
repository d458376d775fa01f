// The report's results section, headed by the one F_s table of `results` (fs_table.h): the
// same rows, each number whole in its cell's data-value, with the columns no point fills left
// out; then each point's notes, its bisection chains drawn as bracket ladders (inline SVG: the
// force of every trial in the order it ran, filled where it arrested, open where it flowed) and
// F_s(T); then F_f where the study measures it.
#pragma once

#include <string>

#include "report/results_view.h"

namespace wetsweep {

std::string fs_section_html(const ResultsView& v);

}  // namespace wetsweep
