#include "studies/scene_layers.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "studies/canonical.h"
#include "studies/scene_checks.h"

namespace fracmap::study::detail {

namespace {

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

  check_scene(s, set_at, src.origin, d);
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
