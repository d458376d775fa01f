#include "spec/schema_writer.h"

#include <fmt/format.h>

#include <cmath>

namespace wetsim {

using nlohmann::json;

nlohmann::json SchemaWriter::object(std::string_view description) const {
  json o = {{"type", "object"},
            {"description", std::string(description)},
            {"properties", properties_},
            {"additionalProperties", false}};
  if (!required_.empty()) o["required"] = required_;
  return o;
}

void SchemaWriter::put(std::string_view key, json p, const json& fallback, const Doc& doc,
                       std::string_view allowed) {
  // fmt, not operator+: GCC 12 warns falsely (-Wrestrict) on that chain of std::string sums.
  const std::string text = allowed.empty()    ? std::string(doc.text)
                           : doc.text.empty() ? fmt::format("Allowed: {}.", allowed)
                                              : fmt::format("{} Allowed: {}.", doc.text, allowed);
  p["description"] = text;
  if (!doc.unit.empty()) p["unit"] = std::string(doc.unit);  // an annotation keyword
  if (fallback.is_null()) {
    required_.push_back(std::string(key));
  } else {
    p["default"] = fallback;
  }
  properties_[std::string(key)] = std::move(p);
}

void SchemaWriter::number(std::string_view key, double& x, const Range& r, const Doc& doc) {
  json p = {{"type", "number"}};
  if (std::isfinite(r.lo)) p[r.lo_open ? "exclusiveMinimum" : "minimum"] = r.lo;
  if (std::isfinite(r.hi)) p[r.hi_open ? "exclusiveMaximum" : "maximum"] = r.hi;
  put(key, std::move(p), r.contains(x) ? json(x) : json(), doc, r.describe(key));
}

void SchemaWriter::number_of(std::string_view key, double& x, std::span<const double> values,
                             const Doc& doc) {
  json p = {{"enum", json::array()}};
  bool known = false;
  for (double v : values) {
    p["enum"].push_back(v);
    known = known || v == x;
  }
  put(key, std::move(p), known ? json(x) : json(), doc, "");
}

void SchemaWriter::boolean(std::string_view key, bool& b, const Doc& doc) {
  put(key, {{"type", "boolean"}}, b, doc, "");
}

void SchemaWriter::choice(std::string_view key, std::string& s, Choices choices, const Doc& doc) {
  json p = {{"type", "string"}, {"enum", json::array()}};
  bool known = false;
  for (std::string_view c : choices) {
    p["enum"].push_back(std::string(c));
    known = known || c == s;
  }
  // A default outside the choices is one resolved from other fields (bridge_events): none here,
  // and not required either.
  put(key, std::move(p), known ? json(s) : json(), doc, "");
  if (!known) required_.erase(required_.end() - 1);
}

void SchemaWriter::text(std::string_view key, std::string& s, std::string_view allowed,
                        const Doc& doc) {
  put(key, {{"type", "string"}}, s, doc, allowed);
}

}  // namespace wetsim
