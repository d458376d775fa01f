// The walkers of the run-folder documents (result.json, progress.json, the answers of
// `wetsim spec --batch`). Each document is a struct whose static `fields(v, doc)` names every
// member once, with a description; three walkers read that one list:
//   write_document   struct -> JSON (wetsim, when it writes the file);
//   read_document    JSON -> struct (the driver, the reports), naming the field it refuses;
//   document_schema  the JSON Schema (draft 2020-12) the reference pages are generated from.
// An optional member that is absent is written as null and read from null or a missing key;
// keys the struct does not name (a newer writer's, the checksum) are ignored by the reader.
#pragma once

#include <fmt/format.h>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace wetcontract {

// A document that does not say what its struct needs: "<where>: <key path>: <why>".
class DocumentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <class T>
concept Document = requires { typename T::is_document; };

namespace detail {

template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};
template <class T>
struct is_vector : std::false_type {};
template <class T>
struct is_vector<std::vector<T>> : std::true_type {};

}  // namespace detail

template <Document D>
nlohmann::json write_document(const D& d);

class DocumentWriter {
 public:
  template <class T>
  void operator()(const char* key, const T& v, const char* /*description*/) {
    j_[key] = value(v);
  }
  nlohmann::json take() { return std::move(j_); }

 private:
  template <class T>
  static nlohmann::json value(const T& v) {
    if constexpr (Document<T>) {
      return write_document(v);
    } else if constexpr (detail::is_optional<T>::value) {
      return v ? value(*v) : nlohmann::json(nullptr);
    } else if constexpr (detail::is_vector<T>::value) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& x : v) a.push_back(value(x));
      return a;
    } else {
      return nlohmann::json(v);
    }
  }
  nlohmann::json j_ = nlohmann::json::object();
};

template <Document D>
nlohmann::json write_document(const D& d) {
  DocumentWriter w;
  D::fields(w, d);
  return w.take();
}

template <Document D>
D read_document(const nlohmann::json& j, const std::string& where);

class DocumentReader {
 public:
  DocumentReader(const nlohmann::json& j, std::string where) : j_(j), where_(std::move(where)) {}

  template <class T>
  void operator()(const char* key, T& v, const char* /*description*/) {
    const auto it = j_.find(key);
    const bool absent = it == j_.end() || it->is_null();
    const std::string at = where_ + "." + key;
    if constexpr (detail::is_optional<T>::value) {
      if (absent) {
        v.reset();
      } else {
        v.emplace();
        value(*it, *v, at);
      }
    } else {
      if (absent) fail(at, "missing");
      value(*it, v, at);
    }
  }

 private:
  [[noreturn]] static void fail(const std::string& at, const std::string& why) {
    throw DocumentError(fmt::format("{}: {}", at, why));
  }
  template <class T>
  static void value(const nlohmann::json& j, T& v, const std::string& at) {
    if constexpr (Document<T>) {
      if (!j.is_object()) fail(at, "not an object");
      v = read_document<T>(j, at);
    } else if constexpr (detail::is_vector<T>::value) {
      if (!j.is_array()) fail(at, "not an array");
      v.clear();
      for (std::size_t k = 0; k < j.size(); ++k) {
        v.emplace_back();
        value(j[k], v.back(), fmt::format("{}[{}]", at, k));
      }
    } else if constexpr (std::is_same_v<T, nlohmann::json>) {
      v = j;
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!j.is_string()) fail(at, "not a string");
      v = j.get<std::string>();
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!j.is_boolean()) fail(at, "not true or false");
      v = j.get<bool>();
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!j.is_number()) fail(at, "not a number");
      v = j.get<T>();
    } else if constexpr (std::is_unsigned_v<T>) {
      if (!j.is_number_unsigned()) fail(at, "not a non-negative integer");
      v = j.get<T>();
    } else {
      static_assert(std::is_integral_v<T>, "a document member of an unknown type");
      if (!j.is_number_integer()) fail(at, "not an integer");
      v = j.get<T>();
    }
  }
  const nlohmann::json& j_;
  std::string where_;
};

// `where` names the document in errors ("run/result.json").
template <Document D>
D read_document(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw DocumentError(fmt::format("{}: not a JSON object", where));
  D d;
  DocumentReader r(j, where);
  D::fields(r, d);
  return d;
}

template <Document D>
nlohmann::json document_schema(const std::string& description);

class DocumentSchemaWriter {
 public:
  template <class T>
  void operator()(const char* key, const T& /*v*/, const char* description) {
    nlohmann::json p = type_of<T>();
    p["description"] = description;
    properties_[key] = std::move(p);
    if (!detail::is_optional<T>::value) required_.push_back(key);
  }
  nlohmann::json object(const std::string& description) const {
    return {{"type", "object"},
            {"description", description},
            {"properties", properties_},
            {"required", required_}};
  }

 private:
  template <class T>
  static nlohmann::json type_of() {
    if constexpr (Document<T>) {
      return document_schema<T>("");
    } else if constexpr (detail::is_optional<T>::value) {
      nlohmann::json inner = type_of<typename T::value_type>();
      return {{"anyOf", {inner, {{"type", "null"}}}}};
    } else if constexpr (detail::is_vector<T>::value) {
      return {{"type", "array"}, {"items", type_of<typename T::value_type>()}};
    } else if constexpr (std::is_same_v<T, nlohmann::json>) {
      return nlohmann::json::object();
    } else if constexpr (std::is_same_v<T, std::string>) {
      return {{"type", "string"}};
    } else if constexpr (std::is_same_v<T, bool>) {
      return {{"type", "boolean"}};
    } else if constexpr (std::is_floating_point_v<T>) {
      return {{"type", "number"}};
    } else if constexpr (std::is_unsigned_v<T>) {
      return {{"type", "integer"}, {"minimum", 0}};
    } else {
      return {{"type", "integer"}};
    }
  }
  nlohmann::json properties_ = nlohmann::json::object();
  nlohmann::json required_ = nlohmann::json::array();
};

template <Document D>
nlohmann::json document_schema(const std::string& description) {
  DocumentSchemaWriter s;
  const D d{};
  D::fields(s, d);
  nlohmann::json o = s.object(description.empty() ? D::kDescription : description);
  return o;
}

}  // namespace wetcontract
