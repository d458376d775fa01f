#include "report/trials_csv.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace wetsweep {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The fields of one line; quoted fields may hold commas and "" for a quote.
std::vector<std::string> fields_of(const std::string& line, const std::string& where) {
  std::vector<std::string> out(1);
  bool in_quotes = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  if (in_quotes) throw TrialsCsvError(fmt::format("{}: a quote is not closed", where));
  return out;
}

double number(const std::string& text, const std::string& where, const char* field) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(v)) {
    throw TrialsCsvError(
        fmt::format("{}: {}: not a finite number (got \"{}\")", where, field, text));
  }
  return v;
}

}  // namespace

void write_trials_csv(const std::map<std::string, std::vector<ThresholdTrial>>& by_point,
                      std::ostream& out) {
  out << kTrialsCsvHeader << "\n";
  for (const auto& [point, trials] : by_point) {
    for (const ThresholdTrial& t : trials) {
      out << fmt::format("{},{},{},{},{},{}\n", quoted(point), t.seed, t.F, t.length,
                         t.arrested ? 1 : 0, t.arrested ? fmt::format("{}", t.arrest_time) : "");
    }
  }
}

void read_trials_csv(std::istream& in, const std::string& name,
                     std::map<std::string, std::vector<ThresholdTrial>>& by_point) {
  std::string line;
  if (!std::getline(in, line) || fields_of(line, name + ":1") != fields_of(kTrialsCsvHeader, "")) {
    throw TrialsCsvError(fmt::format("{}:1: not a trials file: the first line must be \"{}\"", name,
                                     kTrialsCsvHeader));
  }
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    const std::string where = fmt::format("{}:{}", name, n);
    const std::vector<std::string> f = fields_of(line, where);
    if (f.size() != 6) {
      throw TrialsCsvError(
          fmt::format("{}: {} fields, expected 6 ({})", where, f.size(), kTrialsCsvHeader));
    }
    ThresholdTrial t;
    const double seed = number(f[1], where, "seed");
    if (seed != std::floor(seed) || std::fabs(seed) > 9e15) {
      throw TrialsCsvError(fmt::format("{}: seed: not an integer (got \"{}\")", where, f[1]));
    }
    t.seed = static_cast<std::int64_t>(seed);
    t.F = number(f[2], where, "F_e");
    t.length = number(f[3], where, "length");
    if (!(t.length > 0)) {
      throw TrialsCsvError(fmt::format("{}: length: must be > 0 tau (got {})", where, f[3]));
    }
    if (f[4] != "0" && f[4] != "1") {
      throw TrialsCsvError(fmt::format("{}: arrested: must be 0 or 1 (got \"{}\")", where, f[4]));
    }
    t.arrested = f[4] == "1";
    if (t.arrested) {
      t.arrest_time = number(f[5], where, "arrest_time");
      if (t.arrest_time < 0 || t.arrest_time > t.length) {
        throw TrialsCsvError(fmt::format("{}: arrest_time: must lie in [0, length = {}] (got {})",
                                         where, f[3], f[5]));
      }
    } else if (!f[5].empty()) {
      throw TrialsCsvError(
          fmt::format("{}: arrest_time: must be empty for a trial that did not arrest", where));
    }
    by_point[f[0]].push_back(t);
  }
}

}  // namespace wetsweep
