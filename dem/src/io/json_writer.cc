#include "dem/io/json_writer.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "dem/core/error.h"

namespace dem::io {

namespace {
void write_string(std::ostream& out, const std::string& s) {
  out << '"';
  for (const char c : s) {
    switch (c) {
      case '"': out << "\\\""; break;
      case '\\': out << "\\\\"; break;
      case '\n': out << "\\n"; break;
      case '\t': out << "\\t"; break;
      case '\r': out << "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          out << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
        else
          out << c;
    }
  }
  out << '"';
}
}  // namespace

Json Json::raw(std::string text) {
  Json j;
  j.value_ = Raw{std::move(text)};
  return j;
}

Json& Json::set(const std::string& key, Json value) {
  auto* obj = std::get_if<std::shared_ptr<Object>>(&value_);
  if (!obj) throw std::logic_error("Json::set on a non-object");
  for (auto& [k, v] : **obj)
    if (k == key) {
      v = std::move(value);
      return *this;
    }
  (*obj)->emplace_back(key, std::move(value));
  return *this;
}

Json& Json::push(Json value) {
  auto* arr = std::get_if<std::shared_ptr<Array>>(&value_);
  if (!arr) throw std::logic_error("Json::push on a non-array");
  (*arr)->push_back(std::move(value));
  return *this;
}

void Json::write(std::ostream& out, int indent) const {
  const std::string pad(indent + 2, ' '), end_pad(indent, ' ');
  std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::nullptr_t>) {
          out << "null";
        } else if constexpr (std::is_same_v<T, bool>) {
          out << (v ? "true" : "false");
        } else if constexpr (std::is_same_v<T, double>) {
          if (!std::isfinite(v)) {
            out << "null";
          } else {
            std::ostringstream s;
            s << std::setprecision(17) << v;
            out << s.str();
          }
        } else if constexpr (std::is_same_v<T, std::string>) {
          write_string(out, v);
        } else if constexpr (std::is_same_v<T, Raw>) {
          out << v.text;
        } else if constexpr (std::is_same_v<T, std::shared_ptr<Array>>) {
          if (v->empty()) {
            out << "[]";
            return;
          }
          out << "[\n";
          for (std::size_t i = 0; i < v->size(); ++i) {
            out << pad;
            (*v)[i].write(out, indent + 2);
            out << (i + 1 < v->size() ? ",\n" : "\n");
          }
          out << end_pad << ']';
        } else {
          if (v->empty()) {
            out << "{}";
            return;
          }
          out << "{\n";
          for (std::size_t i = 0; i < v->size(); ++i) {
            out << pad;
            write_string(out, (*v)[i].first);
            out << ": ";
            (*v)[i].second.write(out, indent + 2);
            out << (i + 1 < v->size() ? ",\n" : "\n");
          }
          out << end_pad << '}';
        }
      },
      value_);
}

std::string Json::dump() const {
  std::ostringstream s;
  write(s);
  return s.str();
}

}  // namespace dem::io
