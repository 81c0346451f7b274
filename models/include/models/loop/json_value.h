#pragma once
// A minimal JSON reader for dataset.json (the project's dem::io::Json only writes). Objects keep
// their key order; numbers are doubles. Errors name the file and the line (dem::InputError).
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace models::loop {

class JsonValue {
 public:
  enum class Kind { null, boolean, number, string, array, object };

  Kind kind() const { return kind_; }
  bool is_object() const { return kind_ == Kind::object; }
  bool is_array() const { return kind_ == Kind::array; }
  bool is_string() const { return kind_ == Kind::string; }
  bool is_number() const { return kind_ == Kind::number; }

  /// Member `key` of an object, or nullptr if absent (or not an object).
  const JsonValue* find(const std::string& key) const;
  /// Elements of an array (empty for other kinds).
  const std::vector<JsonValue>& elements() const { return array_; }
  /// Members of an object in file order.
  const std::vector<std::pair<std::string, JsonValue>>& members() const { return object_; }
  double number() const { return number_; }
  bool boolean() const { return boolean_; }
  const std::string& text() const { return text_; }
  /// Line (1-based) where the value starts in the parsed text.
  int line() const { return line_; }

  /// Parses `text`; `what` (e.g. the file name) prefixes error messages.
  static JsonValue parse(const std::string& text, const std::string& what);
  /// Reads and parses a file.
  static JsonValue parse_file(const std::string& path);

 private:
  friend class JsonParser;
  Kind kind_ = Kind::null;
  double number_ = 0;
  bool boolean_ = false;
  std::string text_;
  std::vector<JsonValue> array_;
  std::vector<std::pair<std::string, JsonValue>> object_;
  int line_ = 0;
};

}  // namespace models::loop
