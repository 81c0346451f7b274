#include "models/loop/json_value.h"

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "dem/core/error.h"

namespace models::loop {

class JsonParser {
 public:
  JsonParser(const std::string& text, const std::string& what) : s_(text), what_(what) {}

  JsonValue document() {
    JsonValue v = value();
    skip();
    if (pos_ != s_.size()) fail("unexpected text after the JSON document");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw dem::InputError(dem::cat(what_, ":", line_, ": invalid JSON: ", message));
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) {
      if (s_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  char peek() {
    skip();
    if (pos_ >= s_.size()) fail("unexpected end of the file");
    return s_[pos_];
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  bool literal(const char* word) {
    const std::string w(word);
    if (s_.compare(pos_, w.size(), w) == 0) {
      pos_ += w.size();
      return true;
    }
    return false;
  }
  std::string string_literal() {
    expect('"');
    std::string out;
    while (true) {
      if (pos_ >= s_.size()) fail("unterminated string");
      const char c = s_[pos_++];
      if (c == '"') break;
      if (c == '\n') fail("line break inside a string");
      if (c == '\\') {
        if (pos_ >= s_.size()) fail("unterminated string");
        const char e = s_[pos_++];
        switch (e) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'u': {
            if (pos_ + 4 > s_.size()) fail("bad \\u escape");
            const unsigned code = unsigned(std::strtoul(s_.substr(pos_, 4).c_str(), nullptr, 16));
            pos_ += 4;
            if (code < 0x80) {
              out += char(code);
            } else if (code < 0x800) {
              out += char(0xC0 | (code >> 6));
              out += char(0x80 | (code & 0x3F));
            } else {
              out += char(0xE0 | (code >> 12));
              out += char(0x80 | ((code >> 6) & 0x3F));
              out += char(0x80 | (code & 0x3F));
            }
            break;
          }
          default: out += e;
        }
      } else {
        out += c;
      }
    }
    return out;
  }
  JsonValue value() {
    JsonValue v;
    const char c = peek();
    v.line_ = line_;
    if (c == '{') {
      ++pos_;
      v.kind_ = JsonValue::Kind::object;
      if (peek() == '}') {
        ++pos_;
        return v;
      }
      while (true) {
        const int key_line = line_;
        std::string key = string_literal();
        for (const auto& m : v.object_)
          if (m.first == key)
            throw dem::InputError(dem::cat(what_, ":", key_line, ": key '", key, "' appears twice"));
        expect(':');
        v.object_.emplace_back(std::move(key), value());
        const char d = peek();
        ++pos_;
        if (d == '}') break;
        if (d != ',') fail("expected ',' or '}' in an object");
      }
    } else if (c == '[') {
      ++pos_;
      v.kind_ = JsonValue::Kind::array;
      if (peek() == ']') {
        ++pos_;
        return v;
      }
      while (true) {
        v.array_.push_back(value());
        const char d = peek();
        ++pos_;
        if (d == ']') break;
        if (d != ',') fail("expected ',' or ']' in an array");
      }
    } else if (c == '"') {
      v.kind_ = JsonValue::Kind::string;
      v.text_ = string_literal();
    } else if (literal("true")) {
      v.kind_ = JsonValue::Kind::boolean;
      v.boolean_ = true;
    } else if (literal("false")) {
      v.kind_ = JsonValue::Kind::boolean;
    } else if (literal("null")) {
      v.kind_ = JsonValue::Kind::null;
    } else {
      const char* begin = s_.c_str() + pos_;
      char* end = nullptr;
      v.number_ = std::strtod(begin, &end);
      if (end == begin) fail(std::string("unexpected character '") + c + "'");
      pos_ += std::size_t(end - begin);
      v.kind_ = JsonValue::Kind::number;
    }
    return v;
  }

  const std::string& s_;
  std::string what_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

const JsonValue* JsonValue::find(const std::string& key) const {
  for (const auto& m : object_)
    if (m.first == key) return &m.second;
  return nullptr;
}

JsonValue JsonValue::parse(const std::string& text, const std::string& what) {
  return JsonParser(text, what).document();
}

JsonValue JsonValue::parse_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw dem::InputError(path + ": cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path);
}

}  // namespace models::loop
