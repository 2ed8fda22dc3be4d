#pragma once
// Reading a results document that may come from another machine: every access names the field
// that is missing or of the wrong type ("FILE: FIELD: problem"), never a JSON library's message.

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>

#include "gaitgen/io/json.hpp"
#include "gaitgen/robustness/checks.hpp"

namespace gaitgen::robustness::fields {

/// The first top-level field in which two JSON objects differ (a key missing on one side counts);
/// "?" when they do not. For messages that say why two recorded suites or scenarios differ.
inline std::string FirstDifferentField(const io::Json& a, const io::Json& b) {
  for (const auto& [k, v] : a.items())
    if (!b.contains(k) || b[k] != v) return k;
  for (const auto& [k, v] : b.items())
    if (!a.contains(k)) return k;
  return "?";
}

/// The part of the suite a results document holds, as the command line chose it: its `suite.only`
/// patterns as `--only "P1" --only "P2"`; "" for a whole suite. The caller has checked that
/// `suite.only`, where present, is a list of strings (results_schema.cpp, or its own reader).
inline std::string OnlyFlags(const io::Json& suite) {
  std::string flags;
  if (suite.contains("only"))
    for (const io::Json& p : suite["only"]) flags += fmt::format("{}--only {}", flags.empty() ? "" : " ", p.dump());
  return flags;
}

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw ResultsError(fmt::format("{}: {}: {}", source_, field, what));
  }

  const io::Json& At(const io::Json& obj, const char* key, const std::string& where) const {
    const std::string field = where.empty() ? key : where + "." + key;
    if (!obj.is_object()) Fail(where.empty() ? "(top level)" : where, "expected an object");
    const auto it = obj.find(key);
    if (it == obj.end()) Fail(field, "missing");
    return *it;
  }
  const io::Json& Array(const io::Json& obj, const char* key, const std::string& where) const {
    const io::Json& v = At(obj, key, where);
    if (!v.is_array()) Fail(Name(key, where), fmt::format("expected a list, got {}", v.type_name()));
    return v;
  }
  std::string String(const io::Json& obj, const char* key, const std::string& where) const {
    const io::Json& v = At(obj, key, where);
    if (!v.is_string()) Fail(Name(key, where), fmt::format("expected a string, got {}", v.type_name()));
    return v.get<std::string>();
  }
  bool Bool(const io::Json& obj, const char* key, const std::string& where) const {
    const io::Json& v = At(obj, key, where);
    if (!v.is_boolean()) Fail(Name(key, where), fmt::format("expected true or false, got {}", v.type_name()));
    return v.get<bool>();
  }
  double Number(const io::Json& obj, const char* key, const std::string& where) const {
    const io::Json& v = At(obj, key, where);
    if (!v.is_number()) Fail(Name(key, where), fmt::format("expected a number, got {}", v.type_name()));
    return v.get<double>();
  }
  /// A number, or NaN when the field is null (gaitgen writes null for "not measured").
  double NumberOrNaN(const io::Json& obj, const char* key, const std::string& where) const {
    const io::Json& v = At(obj, key, where);
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) Fail(Name(key, where), fmt::format("expected a number or null, got {}", v.type_name()));
    return v.get<double>();
  }
  /// An optional number: NaN when absent or null.
  double OptionalNumber(const io::Json& obj, const char* key, const std::string& where) const {
    if (!obj.is_object() || !obj.contains(key)) return std::numeric_limits<double>::quiet_NaN();
    return NumberOrNaN(obj, key, where);
  }
  const std::string& source() const { return source_; }

 private:
  static std::string Name(const char* key, const std::string& where) { return where.empty() ? key : where + "." + key; }
  std::string source_;
};

}  // namespace gaitgen::robustness::fields
