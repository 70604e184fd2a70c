#include "studies/toml_read.h"

#include <algorithm>
#include <cstdint>
#include <tuple>

#include <fmt/format.h>

#include "studies/canonical.h"
#include "studies/toml_scan.h"

namespace fracmap::study {

std::string Diagnostic::str() const {
  if (where.line == 0) return fmt::format("{}: {}", where.file, message);
  return fmt::format("{}:{}:{}: {}", where.file, where.line, where.column, message);
}

namespace {
std::string join_diagnostics(const std::vector<Diagnostic>& list) {
  std::string s;
  for (const auto& d : list) {
    if (!s.empty()) s += '\n';
    s += d.str();
  }
  return s;
}
}  // namespace

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}


}  // namespace fracmap::study

namespace fracmap::study::detail {

void Diagnostics::error(Location where, std::string message) {
  list_.push_back(Diagnostic{std::move(where), std::move(message)});
}

void Diagnostics::throw_if_any() const {
  if (list_.empty()) return;
  std::vector<Diagnostic> sorted = list_;
  auto key = [](const Diagnostic& x) {
    return std::tie(x.where.file, x.where.line, x.where.column, x.message);
  };
  std::stable_sort(sorted.begin(), sorted.end(),
                   [&](const Diagnostic& a, const Diagnostic& b) { return key(a) < key(b); });
  // The same base-scene problem shows up once per point: report it once.
  sorted.erase(std::unique(sorted.begin(), sorted.end(),
                           [&](const Diagnostic& a, const Diagnostic& b) { return key(a) == key(b); }),
               sorted.end());
  throw InputError(std::move(sorted));
}

Location locate(std::string_view file, const toml::source_region& r) {
  return Location{std::string(file), r.begin.line, r.begin.column};
}

namespace {

// The innermost '[' still open at (line, column) of text, outside strings
// and comments; {0, 0} if none. A table header's brackets close on their
// own line, so what remains open is an array.
std::pair<std::uint32_t, std::uint32_t> open_bracket_before(std::string_view text, std::uint32_t line,
                                                            std::uint32_t column) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> open;
  scan_toml(text, [&](const TomlChar& c) {
    if (c.line > line || (c.line == line && c.column >= column)) return false;
    if (c.context != TomlContext::code) return true;
    if (text[c.index] == '[') open.emplace_back(c.line, c.column);
    if (text[c.index] == ']' && !open.empty()) open.pop_back();
    return true;
  });
  return open.empty() ? std::pair<std::uint32_t, std::uint32_t>{0, 0} : open.back();
}

}  // namespace

std::optional<toml::table> parse_toml(std::string_view text, std::string_view file,
                                      Diagnostics& d) {
  TomlChar hazard;
  char32_t cp = 0;
  if (find_non_ascii_hazard(text, hazard, cp)) {
    const std::string what = fmt::format("character U+{:04X}", static_cast<std::uint32_t>(cp));
    d.error(Location{std::string(file), hazard.line, hazard.column},
            hazard.context == TomlContext::code
                ? fmt::format("syntax error: {} outside a string or comment (keys and bare values are "
                              "ASCII; a string opens with a quote after a blank, '=', '[', '{{' or ',')", what)
            : hazard.escaped
                ? fmt::format("syntax error: {} after a backslash is not an escape (valid: \\ \\\" \\n "
                              "\\t \\uXXXX ...)", what)
                : fmt::format("{} first on a line continued by a line-ending backslash: toml++ 3.3.0 "
                              "mishandles it; put it on the line of the backslash or drop the backslash",
                              what));
    return std::nullopt;
  }
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    Location at = locate(file, e.source());
    // An array left open is found where the parser gives up, often lines
    // later: name the line where it was opened.
    const auto [ol, oc] = open_bracket_before(text, at.line, at.column);
    if (ol != 0 && ol < at.line) {
      d.error(Location{std::string(file), ol, oc},
              fmt::format("syntax error: this array is not closed with ']' (the parser stopped at line {}: {})",
                          at.line, e.description()));
      return std::nullopt;
    }
    d.error(at, fmt::format("syntax error: {}", e.description()));
    return std::nullopt;
  }
}

std::vector<std::pair<const toml::key*, const toml::node*>> in_file_order(const toml::table& t) {
  std::vector<std::pair<const toml::key*, const toml::node*>> out;
  for (auto it = t.begin(); it != t.end(); ++it) out.emplace_back(&it->first, &it->second);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const auto& sa = a.first->source().begin;
    const auto& sb = b.first->source().begin;
    return std::tie(sa.line, sa.column) < std::tie(sb.line, sb.column);
  });
  return out;
}

std::string node_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: return "nothing";
  }
  return "a value";
}

std::string node_label(const toml::node& n) {
  if (n.is_string()) return n.as_string()->get();
  if (n.is_integer()) return std::to_string(n.as_integer()->get());
  if (n.is_floating_point()) {
    const double v = n.as_floating_point()->get();
    return std::isfinite(v) ? format_double(v) : fmt::format("{}", v);
  }
  if (n.is_boolean()) return n.as_boolean()->get() ? "true" : "false";
  if (const toml::array* a = n.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (i > 0) s += ", ";
      s += node_label(*a->get(i));
    }
    return s + "]";
  }
  if (const toml::table* t = n.as_table()) {
    std::string s;
    for (const auto& [k, v] : in_file_order(*t)) {
      if (!s.empty()) s += " ";
      s += fmt::format("{}={}", k->str(), node_label(*v));
    }
    return s;
  }
  return "?";
}

std::string node_json(const toml::node& n) {
  if (n.is_string()) return json_quote(n.as_string()->get());
  if (n.is_integer()) return std::to_string(n.as_integer()->get());
  if (n.is_floating_point()) {
    const double v = n.as_floating_point()->get();
    return std::isfinite(v) ? format_double(v) : "null";
  }
  if (n.is_boolean()) return n.as_boolean()->get() ? "true" : "false";
  if (const toml::array* a = n.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) {
      if (i > 0) s += ",";
      s += node_json(*a->get(i));
    }
    return s + "]";
  }
  if (const toml::table* t = n.as_table()) {
    std::string s = "{";
    for (const auto& [k, v] : in_file_order(*t)) {
      if (s.size() > 1) s += ",";
      s += json_quote(k->str()) + ":" + node_json(*v);
    }
    return s + "}";
  }
  return "null";
}

}  // namespace fracmap::study::detail
