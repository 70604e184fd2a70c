#include "studies/keys.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "studies/canonical.h"

namespace fracmap::study::detail {

namespace {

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

}  // namespace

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

}  // namespace fracmap::study::detail
