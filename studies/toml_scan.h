#pragma once
// A lexical walk over TOML text that knows only comments and the four kinds
// of string (a quote opens one after a blank, '=', '[', '{' or ','): enough to locate things the parser reports badly or not at all
// (an array left open, characters toml++ 3.3.0 mishandles). It never judges
// validity; toml++ does.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string_view>

namespace fracmap::study::detail {

enum class TomlContext { code, comment, string };

struct TomlChar {
  std::size_t index = 0;     // byte offset
  std::uint32_t line = 1;    // 1-based
  std::uint32_t column = 1;  // 1-based, in code points, as toml++ counts
  TomlContext context = TomlContext::code;
  bool escaped = false;      // the byte after a backslash in a basic string
  bool continued = false;    // first non-blank after a multi-line string's line-ending backslash
};

// Calls visit for every byte of text but UTF-8 continuation bytes, in order,
// until it returns false.
void scan_toml(std::string_view text, const std::function<bool(const TomlChar&)>& visit);

// The first code point past ASCII at which toml++ 3.3.0 (Debian 12) tests
// for Unicode whitespace and can reach __builtin_unreachable (upstream issues
// 190 and 295): outside strings and comments, after a backslash, or first on
// a line continued by a line-ending backslash. Sets cp to the code point.
// A leading byte-order mark and bytes that are not UTF-8 (the parser reports
// those) are skipped.
bool find_non_ascii_hazard(std::string_view text, TomlChar& at, char32_t& cp);

}  // namespace fracmap::study::detail
