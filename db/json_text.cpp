#include "db/json_text.h"

#include <cmath>

#include <fmt/format.h>

namespace fracmap::db {

std::string json_quote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('"');
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
          out.push_back(c);
        }
    }
  }
  out.push_back('"');
  return out;
}

JsonObject& JsonObject::add_raw(std::string_view key, std::string_view json) {
  if (text_.size() > 1) text_.push_back(',');
  text_ += json_quote(key);
  text_.push_back(':');
  text_ += json;
  return *this;
}

JsonObject& JsonObject::add(std::string_view key, std::string_view text) { return add_raw(key, json_quote(text)); }

JsonObject& JsonObject::add(std::string_view key, bool value) { return add_raw(key, value ? "true" : "false"); }

JsonObject& JsonObject::add(std::string_view key, double value) {
  return std::isfinite(value) ? add_raw(key, fmt::format("{}", value)) : add_raw(key, "null");
}

JsonObject& JsonObject::add(std::string_view key, const std::optional<double>& value) {
  return value ? add(key, *value) : add_raw(key, "null");
}

JsonObject& JsonObject::add(std::string_view key, const std::vector<JsonObject>& objects) {
  std::string list = "[";
  for (std::size_t k = 0; k < objects.size(); ++k) {
    if (k > 0) list.push_back(',');
    list += objects[k].str();
  }
  list.push_back(']');
  return add_raw(key, list);
}

}  // namespace fracmap::db
