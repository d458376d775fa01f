// Writing HTML by hand, safely: every text goes through escape(); a number is shown with the
// digits it carries and kept whole in the cell's data-value attribute; the page's CSS is inline,
// so a page needs nothing but the figures beside it.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace wetsweep::html {

inline std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// <td data-key="K" data-value="0.0087500000000000008">0.00875</td>; "-" and no value where the
// JSON value is null or absent.
inline std::string number_cell(const nlohmann::json& obj, const char* key, const char* shown = "{:.5g}") {
  if (!obj.is_object() || !obj.contains(key) || !obj[key].is_number())
    return fmt::format("<td data-key=\"{}\">-</td>", key);
  const double v = obj[key].get<double>();
  return fmt::format("<td data-key=\"{}\" data-value=\"{}\">{}</td>", key, obj[key].dump(),
                     std::isfinite(v) ? fmt::format(fmt::runtime(shown), v) : "-");
}

inline std::string text_cell(const std::string& text) { return "<td>" + escape(text) + "</td>"; }

inline constexpr const char* kStyle = R"css(
body { font-family: sans-serif; margin: 2em auto; max-width: 75em; color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
th { background: #f2f2f2; } td.text, th.text { text-align: left; }
pre { background: #f7f7f7; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
figure { display: inline-block; margin: 0.5em; vertical-align: top; }
figure img { max-width: 36em; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; } .withheld { color: #a00; } .note { color: #555; }
)css";

}  // namespace wetsweep::html
