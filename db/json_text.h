#pragma once
// Minimal JSON text helpers for what the db module writes itself (library
// versions, query results). Not a parser.
#include <string>
#include <string_view>

namespace fracmap::db {

// s as a JSON string literal, quotes included. Bytes >= 0x80 pass through
// (SQLite text is UTF-8); control characters are escaped.
std::string json_quote(std::string_view s);

}  // namespace fracmap::db
