#include "studies/toml_scan.h"

#include <string>

namespace fracmap::study::detail {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// The code point of the UTF-8 sequence at text[i], or 0 if it is not one.
char32_t decode_utf8(std::string_view text, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned lead = b(i);
  std::size_t n = 0;
  char32_t cp = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    n = 1;
    cp = lead & 0x1Fu;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    n = 2;
    cp = lead & 0x0Fu;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    n = 3;
    cp = lead & 0x07u;
  } else {
    return 0;
  }
  if (i + n >= text.size()) return 0;
  for (std::size_t k = 1; k <= n; ++k) {
    if ((b(i + k) & 0xC0u) != 0x80u) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3Fu);
  }
  const char32_t least[] = {0, 0x80, 0x800, 0x10000};
  if (cp < least[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return cp;
}

// Whether a quote at text[i] starts a string. toml++ reads a value that does
// not start with a quote as one word up to a blank, ',', ']', '}' or '#',
// quotes included (`0x1"é"`), and tests each of its characters for
// whitespace; so a quote glued to a preceding character is taken as part of
// such a word. A quoted dotted-key segment (a."b") is read so too: harmless,
// fracmap's keys are ASCII.
bool opens_string(std::string_view text, std::size_t i) {
  if (i == 0) return true;
  switch (text[i - 1]) {
    case ' ': case '\t': case '\r': case '\n': case '=': case '[': case '{': case ',': return true;
    default: return false;
  }
}

}  // namespace

void scan_toml(std::string_view text, const std::function<bool(const TomlChar&)>& visit) {
  enum class State { code, comment, basic, literal, ml_basic, ml_literal };
  State state = State::code;
  TomlChar at;
  at.column = 0;
  bool escaped = false;
  bool continued = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if ((static_cast<unsigned char>(ch) & 0xC0u) == 0x80u) continue;  // inside a code point
    ++at.column;
    at.index = i;
    at.escaped = escaped;
    at.continued = continued && !is_blank(ch);
    std::size_t skip = 0;  // delimiter bytes after this one
    switch (state) {
      case State::code:
        at.context = TomlContext::code;
        if (ch == '#') {
          state = State::comment;
          at.context = TomlContext::comment;
        } else if ((ch == '"' || ch == '\'') && opens_string(text, i)) {
          const bool multi = text.substr(i, 3) == std::string(3, ch);
          state = ch == '"' ? (multi ? State::ml_basic : State::basic)
                            : (multi ? State::ml_literal : State::literal);
          at.context = TomlContext::string;
          skip = multi ? 2 : 0;
        }
        break;
      case State::comment:
        at.context = ch == '\n' ? TomlContext::code : TomlContext::comment;
        if (ch == '\n') state = State::code;
        break;
      case State::basic:
      case State::literal:
        at.context = TomlContext::string;
        if (escaped) {
          escaped = false;
        } else if (ch == '\n') {
          state = State::code;  // unterminated: the parser says so
          at.context = TomlContext::code;
        } else if (state == State::basic && ch == '\\') {
          escaped = true;
        } else if (ch == (state == State::basic ? '"' : '\'')) {
          state = State::code;
        }
        break;
      case State::ml_basic:
      case State::ml_literal: {
        at.context = TomlContext::string;
        const char quote = state == State::ml_basic ? '"' : '\'';
        if (escaped) {
          escaped = false;
          continued = is_blank(ch);  // a line-ending backslash
        } else if (continued) {
          continued = is_blank(ch);
        } else if (state == State::ml_basic && ch == '\\') {
          escaped = true;
        } else if (text.substr(i, 3) == std::string(3, quote)) {
          // Up to two more quotes belong to the string: """a"""" is a".
          std::size_t run = 3;
          while (run < 5 && i + run < text.size() && text[i + run] == quote) ++run;
          skip = run - 1;
          state = State::code;
        }
        break;
      }
    }
    if (!visit(at)) return;
    if (ch == '\n') {
      ++at.line;
      at.column = 0;
    }
    i += skip;
    at.column += static_cast<std::uint32_t>(skip);
  }
}

bool find_non_ascii_hazard(std::string_view text, TomlChar& at, char32_t& cp) {
  bool found = false;
  scan_toml(text, [&](const TomlChar& c) {
    if (static_cast<unsigned char>(text[c.index]) < 0x80u) return true;
    if (c.context == TomlContext::comment) return true;
    if (c.context == TomlContext::string && !c.escaped && !c.continued) return true;
    const char32_t p = decode_utf8(text, c.index);
    if (p == 0 || (c.index == 0 && p == 0xFEFF)) return true;
    at = c;
    cp = p;
    found = true;
    return false;
  });
  return found;
}

}  // namespace fracmap::study::detail
