#pragma once
// Minimal JSON text helpers for what fracmap writes itself (library
// versions, query results, the outcome metrics, `scene --json`). Not a parser.
#include <concepts>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace fracmap::db {

// s as a JSON string literal, quotes included. Bytes >= 0x80 pass through
// (SQLite text is UTF-8); control characters are escaped.
std::string json_quote(std::string_view s);

// One JSON object, written member by member in the order of the calls, with
// no spaces: {"a":1,"b":"x"}. Keys and strings go through json_quote.
// Numbers are fmt's "{}": integers as written, a double as the shortest text
// that reads back to the same double (2 -> 2, 0.1 -> 0.1, 1e21 -> 1e+21).
// A double that is not finite, or an empty optional, is null: JSON has no
// NaN, and NaN never reaches the database.
class JsonObject {
 public:
  JsonObject& add(std::string_view key, std::string_view text);
  JsonObject& add(std::string_view key, const char* text) { return add(key, std::string_view(text)); }
  JsonObject& add(std::string_view key, bool value);
  JsonObject& add(std::string_view key, double value);
  JsonObject& add(std::string_view key, const std::optional<double>& value);
  // Every integer type but bool (and the character types, which are text).
  template <std::integral T>
    requires(!std::same_as<T, bool> && !std::same_as<T, char>)
  JsonObject& add(std::string_view key, T value) {
    if constexpr (std::is_signed_v<T>) {
      return add_raw(key, std::to_string(static_cast<std::int64_t>(value)));
    } else {
      return add_raw(key, std::to_string(static_cast<std::uint64_t>(value)));
    }
  }
  // Nested: an object, an array of objects, null.
  JsonObject& add(std::string_view key, const JsonObject& object) { return add_raw(key, object.str()); }
  JsonObject& add(std::string_view key, const std::vector<JsonObject>& objects);
  JsonObject& add_null(std::string_view key) { return add_raw(key, "null"); }
  // The object's text, closed: {} when nothing was added.
  std::string str() const { return text_ + "}"; }

 private:
  JsonObject& add_raw(std::string_view key, std::string_view json);
  std::string text_ = "{";
};

}  // namespace fracmap::db
