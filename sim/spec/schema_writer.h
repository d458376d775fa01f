// A third walker of the spec's `visit_*` descriptions (json_fields.h has the Reader and the
// Writer): it emits the JSON Schema (draft 2020-12) of one object, each key with its type,
// range, choices, default, description and unit, so that the schema `wetsim spec --schema`
// prints, and the reference generated from it, say exactly what the reader accepts. A field
// whose default lies outside its own range (a stage's duration) has no default and is required.
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>

#include "spec/json_fields.h"

namespace wetsim {

class SchemaWriter {
 public:
  // The object's schema: properties, required, additionalProperties false.
  nlohmann::json object(std::string_view description) const;
  // The properties alone, for schemas that combine several walks.
  const nlohmann::json& properties() const { return properties_; }
  const nlohmann::json& required() const { return required_; }

  template <class Ok>
  void number(std::string_view key, double& x, std::string_view allowed, Ok ok,
              const Doc& doc = {}) {
    nlohmann::json p = {{"type", "number"}};
    put(key, std::move(p), ok(x) ? nlohmann::json(x) : nlohmann::json(), doc, allowed);
  }
  void number(std::string_view key, double& x, const Range& r, const Doc& doc = {});
  void number_of(std::string_view key, double& x, std::span<const double> values,
                 const Doc& doc = {});
  template <class Int>
  void integer(std::string_view key, Int& x, Int lo, std::string_view allowed,
               const Doc& doc = {}) {
    nlohmann::json p = {{"type", "integer"}, {"minimum", lo}};
    put(key, std::move(p), x >= lo ? nlohmann::json(x) : nlohmann::json(), doc, allowed);
  }
  void boolean(std::string_view key, bool& b, const Doc& doc = {});
  void choice(std::string_view key, std::string& s, Choices choices, const Doc& doc = {});
  void text(std::string_view key, std::string& s, std::string_view allowed, const Doc& doc = {});

 private:
  // A null default means none (the key is then required).
  void put(std::string_view key, nlohmann::json p, const nlohmann::json& fallback, const Doc& doc,
           std::string_view allowed);
  nlohmann::json properties_ = nlohmann::json::object();
  nlohmann::json required_ = nlohmann::json::array();
};

}  // namespace wetsim
