#pragma once
// A small JSON value type for run.json and reports: ordered objects, arrays, numbers, strings,
// booleans. Enough to write machine-readable records; parsing is left to deal.II/python.
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace dem::io {

class Json {
 public:
  using Object = std::vector<std::pair<std::string, Json>>;
  using Array = std::vector<Json>;

  Json() : value_(nullptr) {}
  Json(std::nullptr_t) : value_(nullptr) {}
  Json(bool b) : value_(b) {}
  Json(int v) : value_(static_cast<double>(v)) {}
  Json(long v) : value_(static_cast<double>(v)) {}
  Json(long long v) : value_(static_cast<double>(v)) {}
  Json(unsigned v) : value_(static_cast<double>(v)) {}
  Json(unsigned long v) : value_(static_cast<double>(v)) {}
  Json(unsigned long long v) : value_(static_cast<double>(v)) {}
  Json(double v) : value_(v) {}
  Json(const char* s) : value_(std::string(s)) {}
  Json(std::string s) : value_(std::move(s)) {}
  Json(Array a) : value_(std::make_shared<Array>(std::move(a))) {}
  Json(Object o) : value_(std::make_shared<Object>(std::move(o))) {}
  /// Raw, already serialised JSON text (e.g. deal.II's parameter dump), inserted verbatim.
  static Json raw(std::string text);

  static Json object() { return Json(Object{}); }
  static Json array() { return Json(Array{}); }

  /// Sets (or replaces) a key of an object.
  Json& set(const std::string& key, Json value);
  /// Appends to an array.
  Json& push(Json value);

  void write(std::ostream& out, int indent = 0) const;
  std::string dump() const;

 private:
  struct Raw {
    std::string text;
  };
  std::variant<std::nullptr_t, bool, double, std::string, std::shared_ptr<Array>,
               std::shared_ptr<Object>, Raw>
      value_;
};

}  // namespace dem::io
