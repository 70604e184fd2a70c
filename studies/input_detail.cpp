#include "studies/input_detail.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <system_error>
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

namespace {

constexpr std::size_t kMaxParticles = 5'000'000;
constexpr double kMinParticles = 50;

// A unit worth suggesting when a plain SI number looks wrong.
std::string_view common_unit(UnitKind k) {
  switch (k) {
    case UnitKind::length: return "mm";
    case UnitKind::stress: return "MPa";
    case UnitKind::angle: return "deg";
    case UnitKind::viscosity: return "mPa*s";
    case UnitKind::permeability: return "md";
    case UnitKind::flow_rate: return "L/s";
    case UnitKind::time: return "min";
    case UnitKind::density: return "g/cm^3";
    case UnitKind::force: return "kN";
    case UnitKind::velocity: return "km/s";
    case UnitKind::none: return "";
  }
  return "";
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::optional<FieldRef> match_exact(std::string_view s, bool use_aliases) {
  if (use_aliases) {
    for (const Alias& a : aliases()) {
      if (a.alias == s) return FieldRef{find_field(a.key), std::nullopt};
    }
  }
  const auto dot = s.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  std::string_view head = s.substr(0, dot);
  const std::string_view tail = s.substr(dot + 1);
  std::optional<std::size_t> index;
  const auto bracket = head.find('[');
  if (bracket != std::string_view::npos) {
    if (head.back() != ']' || head.substr(0, bracket) != "prefracture") return std::nullopt;
    const std::string_view digits = head.substr(bracket + 1, head.size() - bracket - 2);
    std::size_t n = 0;
    auto res = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (digits.empty() || res.ec != std::errc{} || res.ptr != digits.data() + digits.size()) {
      return std::nullopt;
    }
    index = n;
    head = head.substr(0, bracket);
  }
  const FieldSpec* f = find_field(fmt::format("{}.{}", head, tail));
  if (f == nullptr) return std::nullopt;
  if (index && f->scope != FieldScope::prefracture) return std::nullopt;
  return FieldRef{f, index};
}

std::vector<std::string> key_candidates(bool use_aliases) {
  std::vector<std::string> c;
  for (const FieldSpec& f : scene_fields()) c.emplace_back(f.key);
  if (use_aliases) {
    for (const Alias& a : aliases()) c.emplace_back(a.alias);
  }
  return c;
}

std::string unknown_key_message(std::string_view written, bool use_aliases) {
  const auto cands = key_candidates(use_aliases);
  std::string s;
  // A short name used inside its section: prefracture.alpha -> prefracture.strength_ratio.
  if (const auto dot = written.find('.'); dot != std::string_view::npos) {
    const std::string_view section = written.substr(0, dot);
    const std::string_view rest = written.substr(dot + 1);
    Diagnostics quiet;
    if (auto m = resolve_key(rest, true, Location{}, quiet); m && m->ref.field->section() == section) {
      s = std::string(m->ref.field->key);
      if (m->unit != nullptr) s += fmt::format("_{}", m->unit->suffix);
    }
  }
  if (s.empty()) {
    // First without a unit-looking suffix: sigma_HH_MPa -> sigma_H_MPa.
    for (const UnitSpelling& u : unit_spellings()) {
      const std::string tail = fmt::format("_{}", u.suffix);
      if (written.size() > tail.size() && written.ends_with(tail)) {
        std::string base = suggest(written.substr(0, written.size() - tail.size()), cands);
        if (!base.empty()) {
          s = base + tail;
          break;
        }
      }
    }
  }
  if (s.empty()) s = suggest(written, cands);
  if (s.empty()) return fmt::format("unknown key '{}'", written);
  return fmt::format("unknown key '{}'; did you mean '{}'?", written, s);
}

std::string range_hint(const FieldSpec& f, bool unit_given, std::string_view shown,
                       std::string_view written) {
  if (unit_given || f.unit == UnitKind::none) return "";
  return fmt::format(" (plain numbers are in {}; write \"{} {}\" or a unit suffix such as {}_{})",
                     si_unit_name(f.unit), written, common_unit(f.unit), shown,
                     find_unit_text(f.unit, common_unit(f.unit))->suffix);
}

// A number for field f, in SI; nullopt after reporting.
std::optional<double> number_of(const toml::node& node, const FieldSpec& f,
                                const UnitSpelling* key_unit, const UnitSpelling* default_unit,
                                std::string_view shown, const Location& at, Diagnostics& d,
                                bool& unit_given) {
  unit_given = false;
  if (node.is_integer() || node.is_floating_point()) {
    const double x = node.is_integer() ? static_cast<double>(node.as_integer()->get())
                                       : node.as_floating_point()->get();
    if (!std::isfinite(x)) {
      d.error(at, fmt::format("'{}' must be a finite number", shown));
      return std::nullopt;
    }
    const UnitSpelling* u = key_unit != nullptr ? key_unit : default_unit;
    unit_given = u != nullptr;
    return u != nullptr ? u->to_si(x) : x;
  }
  if (node.is_string()) {
    const std::string_view text = trim(node.as_string()->get());
    if (f.unit == UnitKind::none) {
      d.error(at, fmt::format("'{}' is dimensionless: write a plain number, not \"{}\"", shown,
                              text));
      return std::nullopt;
    }
    double x = 0;
    auto res = std::from_chars(text.data(), text.data() + text.size(), x);
    if (res.ec != std::errc{}) {
      d.error(at, fmt::format("'{}': \"{}\" is not a number with a unit (e.g. \"13 {}\")", shown,
                              text, common_unit(f.unit)));
      return std::nullopt;
    }
    const std::string_view unit = trim(text.substr(static_cast<std::size_t>(res.ptr - text.data())));
    if (unit.empty()) {
      d.error(at, fmt::format("'{}': \"{}\" has no unit; write a plain number for {} or add one "
                              "of: {}",
                              shown, text, si_unit_name(f.unit), valid_unit_texts(f.unit)));
      return std::nullopt;
    }
    if (key_unit != nullptr) {
      d.error(at, fmt::format("'{}': unit given twice (key suffix _{} and \"{}\")", shown,
                              key_unit->suffix, text));
      return std::nullopt;
    }
    const UnitSpelling* u = find_unit_text(f.unit, unit);
    if (u == nullptr) {
      d.error(at, fmt::format("'{}': unknown unit '{}' ({} units: {})", shown, unit,
                              unit_kind_name(f.unit), valid_unit_texts(f.unit)));
      return std::nullopt;
    }
    if (!std::isfinite(x)) {
      d.error(at, fmt::format("'{}' must be a finite number", shown));
      return std::nullopt;
    }
    unit_given = true;
    return u->to_si(x);
  }
  d.error(at, fmt::format("'{}' expects a number{}, got {}", shown,
                          f.unit == UnitKind::none ? "" : " (or a string with a unit)",
                          node_type_name(node)));
  return std::nullopt;
}

bool check_range(double v, const FieldSpec& f, bool unit_given, std::string_view shown,
                 const toml::node& node, const Location& at, Diagnostics& d) {
  if (f.range.contains(v)) return true;
  const std::string written = node_label(node);
  if (f.unit == UnitKind::none) {
    d.error(at, fmt::format("'{}' = {} is out of range {}", shown, written,
                            f.range.describe(f.unit)));
  } else {
    d.error(at, fmt::format("'{}' = {} ({} {}) is out of range {}{}", shown, written,
                            format_double(v), si_unit_name(f.unit), f.range.describe(f.unit),
                            range_hint(f, unit_given, shown, written)));
  }
  return false;
}

void check_duplicate(std::map<std::string, Location>& seen, const Assignment& a, Diagnostics& d) {
  const std::string path = a.ref.path();
  auto [it, inserted] = seen.emplace(path, a.where);
  if (!inserted) {
    d.error(a.where, fmt::format("'{}' sets {} again (first set at {}:{})", a.written, path,
                                 it->second.line, it->second.column));
  }
}

// One `key = value` of a scene section; appended to layer when valid.
void read_entry(std::string_view full_key, const toml::key& k, const toml::node& v,
                std::optional<std::size_t> index, std::string_view file, SceneLayer& layer,
                std::map<std::string, Location>& seen, Diagnostics& d) {
  const Location kat = locate(file, k.source());
  if (v.is_table()) {
    d.error(kat, fmt::format("'{}' is a table; scene keys take values", full_key));
    return;
  }
  auto match = resolve_key(full_key, false, kat, d);
  if (!match) return;
  match->ref.index = index;
  auto value = convert_value(v, *match, nullptr, full_key, file, d);
  if (!value) return;
  Assignment a{match->ref, std::move(*value), kat, std::string(full_key)};
  check_duplicate(seen, a, d);
  layer.sets.push_back(std::move(a));
}

bool is_section(std::string_view s) {
  auto secs = sections();
  return std::find(secs.begin(), secs.end(), s) != secs.end();
}

std::string string_or_error(const toml::node& v, std::string_view key, std::string_view file,
                            Diagnostics& d) {
  if (!v.is_string()) {
    d.error(locate(file, v.source()),
            fmt::format("'{}' expects a string, got {}", key, node_type_name(v)));
    return "";
  }
  return v.as_string()->get();
}

}  // namespace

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

std::optional<KeyMatch> resolve_key(std::string_view written, bool use_aliases, const Location& at,
                                    Diagnostics& d) {
  if (auto r = match_exact(written, use_aliases)) return KeyMatch{*r, nullptr};
  // Split a unit suffix off the right: radius_min_mm -> radius_min + mm.
  for (std::size_t p = written.rfind('_'); p != std::string_view::npos && p > 0;
       p = written.rfind('_', p - 1)) {
    const std::string_view base = written.substr(0, p);
    const std::string_view suffix = written.substr(p + 1);
    auto r = match_exact(base, use_aliases);
    if (!r) continue;
    const FieldSpec& f = *r->field;
    if (f.unit == UnitKind::none) {
      d.error(at, fmt::format("'{}': {} is dimensionless and takes no unit suffix", written, f.key));
      return std::nullopt;
    }
    const UnitSpelling* u = find_unit_suffix(f.unit, suffix);
    if (u == nullptr) {
      d.error(at, fmt::format("'{}': unknown unit suffix '_{}' ({} units: {})", written, suffix,
                              unit_kind_name(f.unit), valid_unit_suffixes(f.unit)));
      return std::nullopt;
    }
    return KeyMatch{*r, u};
  }
  d.error(at, unknown_key_message(written, use_aliases));
  return std::nullopt;
}

std::optional<Value> convert_value(const toml::node& node, const KeyMatch& key,
                                   const UnitSpelling* default_unit, std::string_view shown,
                                   std::string_view file, Diagnostics& d,
                                   const Location* at_override) {
  const FieldSpec& f = *key.ref.field;
  const Location at = at_override != nullptr ? *at_override : locate(file, node.source());
  bool unit_given = false;
  switch (f.kind) {
    case ValueKind::number: {
      auto x = number_of(node, f, key.unit, default_unit, shown, at, d, unit_given);
      if (!x || !check_range(*x, f, unit_given, shown, node, at, d)) return std::nullopt;
      return Value{*x};
    }
    case ValueKind::number_array: {
      const toml::array* arr = node.as_array();
      if (arr == nullptr) {
        d.error(at, fmt::format("'{}' expects an array of numbers, got {}", shown,
                                node_type_name(node)));
        return std::nullopt;
      }
      std::vector<double> out;
      bool ok = true;
      for (const toml::node& e : *arr) {
        const Location eat = locate(file, e.source());
        auto x = number_of(e, f, key.unit, default_unit, shown, eat, d, unit_given);
        if (!x || !check_range(*x, f, unit_given, shown, e, eat, d)) {
          ok = false;
          continue;
        }
        if (!out.empty() && !(*x > out.back())) {
          d.error(eat, fmt::format("'{}' must be strictly increasing", shown));
          ok = false;
        }
        out.push_back(*x);
      }
      if (!ok) return std::nullopt;
      return Value{std::move(out)};
    }
    case ValueKind::integer: {
      if (!node.is_integer()) {
        d.error(at, fmt::format("'{}' expects an integer, got {}", shown, node_type_name(node)));
        return std::nullopt;
      }
      const std::int64_t i = node.as_integer()->get();
      if (!f.range.contains(static_cast<double>(i))) {
        d.error(at, fmt::format("'{}' = {} is out of range {}", shown, i, f.range.describe(f.unit)));
        return std::nullopt;
      }
      return Value{i};
    }
    case ValueKind::boolean:
      if (!node.is_boolean()) {
        d.error(at, fmt::format("'{}' expects true or false, got {}", shown, node_type_name(node)));
        return std::nullopt;
      }
      return Value{node.as_boolean()->get()};
    case ValueKind::string:
      if (!node.is_string()) {
        d.error(at, fmt::format("'{}' expects a string, got {}", shown, node_type_name(node)));
        return std::nullopt;
      }
      return Value{node.as_string()->get()};
    case ValueKind::enumeration: {
      std::string choices;
      std::vector<std::string> cands;
      for (auto c : f.choices) {
        choices += choices.empty() ? "" : ", ";
        choices += c;
        cands.emplace_back(c);
      }
      if (!node.is_string()) {
        d.error(at, fmt::format("'{}' expects one of {}, got {}", shown, choices,
                                node_type_name(node)));
        return std::nullopt;
      }
      const std::string s = node.as_string()->get();
      if (std::find(f.choices.begin(), f.choices.end(), s) == f.choices.end()) {
        const std::string near = suggest(s, cands);
        d.error(at, fmt::format("'{}': \"{}\" is not one of {}{}", shown, s, choices,
                                near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near)));
        return std::nullopt;
      }
      return Value{s};
    }
  }
  return std::nullopt;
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

void parse_scene_table(const toml::table& root, std::string_view file, SceneSource& out,
                       Diagnostics& d) {
  std::map<std::string, Location> seen;
  for (const auto& [kp, vp] : in_file_order(root)) {
    const toml::key& k = *kp;
    const toml::node& v = *vp;
    const std::string_view key = k.str();
    const Location kat = locate(file, k.source());
    const Location vat = locate(file, v.source());
    if (key == "preset") {
      std::string name = string_or_error(v, key, file, d);
      if (name.empty()) continue;
      if (find_preset(name) == nullptr) {
        std::vector<std::string> names;
        std::string list;
        for (const Preset& p : presets()) {
          names.emplace_back(p.name);
          list += list.empty() ? "" : ", ";
          list += p.name;
        }
        const std::string near = suggest(name, names);
        d.error(vat, fmt::format("unknown preset \"{}\"{}; presets: {}", name,
                                 near.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", near),
                                 list));
        continue;
      }
      out.preset = name;
      out.origin = vat;
      if (out.name.empty()) out.name = name;
    } else if (key == "fidelity") {
      std::string name = string_or_error(v, key, file, d);
      if (name.empty()) continue;
      if (find_fidelity(name) == nullptr) {
        std::vector<std::string> names;
        std::string list;
        for (const Fidelity& f : fidelities()) {
          names.emplace_back(f.name);
          list += list.empty() ? "" : ", ";
          list += f.name;
        }
        const std::string near = suggest(name, names);
        d.error(vat, fmt::format("unknown fidelity \"{}\"{}; fidelities: {}", name,
                                 near.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", near),
                                 list));
        continue;
      }
      out.fidelity = name;
    } else if (key == "name") {
      std::string name = string_or_error(v, key, file, d);
      if (!name.empty()) out.name = name;
    } else if (key == "prefracture") {
      const toml::array* arr = v.as_array();
      if (arr == nullptr) {
        d.error(kat, "'prefracture' must be an array of tables: write [[prefracture]], one per "
                     "pre-fracture");
        continue;
      }
      out.layer.prefracture_count = arr->size();
      out.layer.prefracture_at = kat;
      for (std::size_t i = 0; i < arr->size(); ++i) {
        const toml::node& e = *arr->get(i);
        const toml::table* t = e.as_table();
        if (t == nullptr) {
          d.error(locate(file, e.source()),
                  fmt::format("prefracture entries must be tables, got {}", node_type_name(e)));
          continue;
        }
        for (const auto& [k2, v2] : in_file_order(*t)) {
          read_entry(fmt::format("prefracture.{}", k2->str()), *k2, *v2, i, file, out.layer, seen,
                     d);
        }
      }
    } else if (is_section(key)) {
      const toml::table* t = v.as_table();
      if (t == nullptr) {
        d.error(kat, fmt::format("'{}' must be a table: write [{}]", key, key));
        continue;
      }
      for (const auto& [k2, v2] : in_file_order(*t)) {
        read_entry(fmt::format("{}.{}", key, k2->str()), *k2, *v2, std::nullopt, file, out.layer,
                   seen, d);
      }
    } else {
      Diagnostics quiet;
      auto match = resolve_key(key, true, kat, quiet);
      if (match) {
        d.error(kat, fmt::format("'{}' is not a top-level key; it belongs in [{}]", key,
                                 match->ref.field->section()));
        continue;
      }
      std::vector<std::string> names{"preset", "fidelity", "name"};
      for (auto s : sections()) names.emplace_back(s);
      const std::string near = suggest(key, names);
      d.error(kat, near.empty() ? fmt::format("unknown key '{}'", key)
                                : fmt::format("unknown key '{}'; did you mean '{}'?", key, near));
    }
  }
  if (out.origin.file.empty()) out.origin = Location{std::string(file), 1, 1};
}

engine::Scene resolve_scene(const SceneSource& src, const Fidelity& fidelity,
                            std::span<const SceneLayer* const> extra, Diagnostics& d) {
  const Preset* preset = src.preset.empty() ? nullptr : find_preset(src.preset);
  engine::Scene s = preset ? preset->make() : engine::Scene{};
  s.name = src.name;
  std::map<std::string, Location> set_at;
  std::vector<std::string_view> given;
  auto apply = [&](const SceneLayer& layer) {
    if (layer.prefracture_count) s.prefractures.resize(*layer.prefracture_count);
    for (const Assignment& a : layer.sets) {
      const std::size_t idx = a.ref.index.value_or(0);
      if (a.ref.field->scope == FieldScope::prefracture) {
        if (!a.ref.index && s.prefractures.size() > 1) {
          d.error(a.where, fmt::format("'{}' is ambiguous: the scene has {} pre-fractures; write "
                                       "prefracture[i].{}",
                                       a.written, s.prefractures.size(), a.ref.field->name()));
          continue;
        }
        if (idx >= s.prefractures.size()) {
          d.error(a.where, fmt::format("'{}': the scene has {} pre-fracture(s)", a.written,
                                       s.prefractures.size()));
          continue;
        }
      }
      a.ref.field->set(s, idx, a.value);
      set_at[std::string(a.ref.field->key)] = a.where;
      given.push_back(a.ref.field->key);
    }
  };
  apply(src.layer);
  for (const SceneLayer* layer : extra) apply(*layer);
  apply_fidelity(fidelity, s, given, preset ? preset->material : std::string_view{});

  // Cross-field checks, located at the key that set one of the fields, or
  // at the scene's origin.
  auto where = [&](std::initializer_list<std::string_view> keys) {
    for (auto k : keys) {
      auto it = set_at.find(std::string(k));
      if (it != set_at.end()) return it->second;
    }
    return src.origin;
  };
  auto mpa = [](double pa) { return format_double(pa / 1e6); };
  if (s.sigma_H < s.sigma_h) {
    d.error(where({"confinement.sigma_H", "confinement.sigma_h"}),
            fmt::format("sigma_H ({} MPa) is below sigma_h ({} MPa): sigma_H is the larger "
                        "horizontal stress, on the walls normal to x",
                        mpa(s.sigma_H), mpa(s.sigma_h)));
  }
  const double half = 0.5 * std::min(s.specimen.width, s.specimen.height);
  if (s.borehole_radius >= half) {
    d.error(where({"borehole.radius", "specimen.width", "specimen.height"}),
            fmt::format("borehole.radius ({} m) does not fit in the {} m x {} m specimen",
                        format_double(s.borehole_radius), format_double(s.specimen.width),
                        format_double(s.specimen.height)));
  }
  if (s.inject && s.borehole_radius == 0.0) {
    d.error(where({"injection.enabled", "borehole.radius"}),
            "injection needs a borehole: set borehole.radius > 0 or injection.enabled = false");
  }
  if (s.inject && s.injection.mode == engine::InjectionMode::pressure &&
      s.injection.pressure == 0.0) {
    d.error(where({"injection.mode", "injection.pressure"}),
            "injection.mode = \"pressure\" needs injection.pressure > 0");
  }
  if (s.inject && s.injection.until == engine::InjectionUntil::decided && s.prefractures.empty()) {
    d.error(where({"injection.until", "prefracture.theta"}),
            "injection.until = \"decided\" waits for a pre-fracture's class: add a pre-fracture "
            "or use until = \"duration\"");
  }
  for (std::size_t i = 0; i < s.prefractures.size(); ++i) {
    if (s.prefractures[i].distance >= 0.5 * s.specimen.width) {
      d.error(where({"prefracture.distance", "specimen.width"}),
              fmt::format("prefracture[{}].distance ({} m) puts its centre outside the specimen "
                          "(half-width {} m)",
                          i, format_double(s.prefractures[i].distance),
                          format_double(0.5 * s.specimen.width)));
    }
  }
  if (!s.outputs.snapshot_times.empty() &&
      s.outputs.snapshot_times.back() > s.injection.duration) {
    d.error(where({"outputs.snapshot_times", "injection.duration"}),
            fmt::format("outputs.snapshot_times: {} s is after the end of injection ({} s)",
                        format_double(s.outputs.snapshot_times.back()),
                        format_double(s.injection.duration)));
  }
  const double n = estimated_particle_count(s.specimen);
  if (n > static_cast<double>(kMaxParticles) || n < kMinParticles) {
    d.error(where({"specimen.radius_min", "specimen.radius_ratio", "specimen.width",
                   "specimen.height", "specimen.porosity"}),
            fmt::format("the specimen would hold ~{:.0f} disks (allowed {:.0f} to {}); change "
                        "specimen.radius_min or the fidelity",
                        n, kMinParticles, kMaxParticles));
  }
  return s;
}

bool value_matches(const engine::Scene& s, const Assignment& a) {
  const std::size_t idx = a.ref.index.value_or(0);
  if (a.ref.field->scope == FieldScope::prefracture && idx >= s.prefractures.size()) return false;
  const Value have = a.ref.field->get(s, idx);
  auto close = [](double x, double y) {
    return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));
  };
  if (const double* x = std::get_if<double>(&have)) return close(*x, std::get<double>(a.value));
  if (const auto* xs = std::get_if<std::vector<double>>(&have)) {
    const auto& ys = std::get<std::vector<double>>(a.value);
    if (xs->size() != ys.size()) return false;
    for (std::size_t i = 0; i < xs->size(); ++i) {
      if (!close((*xs)[i], ys[i])) return false;
    }
    return true;
  }
  return have == a.value;
}

}  // namespace fracmap::study::detail
