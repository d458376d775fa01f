// `wetsweep status` and `wetsweep results`: read-only views of the store (they take no
// driver lock; SQLite in WAL mode lets them read while a driver writes).
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace wetsweep {

enum class Format { kTable, kCsv, kJson };

int print_status(const std::string& db, const std::optional<std::string>& study, std::ostream& out);
// `wetsweep collapse STUDY...`: the state points of the studies, y = F_s L/(8 eps) against
// the scaling variable of Eq. (15), and the two fits of collapse.h.
int print_collapse(const std::string& db, const std::vector<std::string>& studies, Format format,
                   std::ostream& out);
int print_results(const std::string& db, const std::string& study, Format format,
                  std::ostream& out);

}  // namespace wetsweep
