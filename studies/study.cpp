#include "studies/study.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include <fmt/format.h>

#include "studies/canonical.h"
#include "studies/scene_layers.h"
#include "studies/study_reader.h"
#include "studies/presets.h"

namespace fracmap::study::detail {

namespace {

// A study's name: non-empty letters, digits, '-', '_' or '.' (it names the
// runs' study in the database and the report's files).
bool valid_study_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
  });
}

constexpr std::array<std::string_view, 6> kStudyTables{"study",  "axes",    "linked",
                                                        "points", "exclude", "overrides"};
constexpr std::array<std::string_view, 5> kStudyKeys{"name", "scene", "fidelity", "seeds",
                                                      "description"};

bool is_section_head(std::string_view s) {
  auto secs = sections();
  if (std::find(secs.begin(), secs.end(), s) != secs.end()) return true;
  return s.starts_with("prefracture[") && s.ends_with("]");
}

std::vector<std::string> to_strings(std::span<const std::string_view> v) {
  return {v.begin(), v.end()};
}

}  // namespace

// Dotted keys under a section (confinement.sigma_H = 3 in TOML is a nested
// table) come back as one name.
void flatten(const toml::table& t, const std::string& prefix, std::vector<Entry>& out) {
  for (const auto& [k, v] : detail::in_file_order(t)) {
    std::string name = prefix + std::string(k->str());
    if (v->is_table() && prefix.empty() && is_section_head(k->str())) {
      flatten(*v->as_table(), name + ".", out);
      continue;
    }
    out.push_back(Entry{std::move(name), k, v});
  }
}


std::string unknown_message(std::string_view what, std::string_view key,
                            std::span<const std::string_view> valid, std::string_view where) {
  const std::string near = suggest(key, to_strings(valid));
  std::string list;
  for (auto v : valid) {
    list += list.empty() ? "" : ", ";
    list += v;
  }
  return fmt::format("unknown {} '{}'{}{}; valid: {}", what, key, where,
                     near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), list);
}

// A unit suffix on a group name (stress_MPa): the unit its members' plain
// numbers are in. The longest matching suffix wins (visc_mPa_s is mPa_s).
const UnitSpelling* group_unit(std::string_view name) {
  for (std::size_t p = name.find('_'); p != std::string_view::npos; p = name.find('_', p + 1)) {
    const std::string_view suffix = name.substr(p + 1);
    for (const UnitSpelling& u : unit_spellings()) {
      if (u.suffix == suffix) return &u;
    }
  }
  return nullptr;
}

std::optional<Assignment> StudyReader::read_one(const Entry& e, const UnitSpelling* default_unit,
                                                std::string_view group) {
  const Location kat = locate(file_, e.key->source());
  auto match = detail::resolve_key(e.name, true, kat, d_);
  if (!match) return std::nullopt;
  const FieldSpec& f = *match->ref.field;
  const UnitSpelling* unit = nullptr;
  if (default_unit != nullptr && match->unit == nullptr) {
    if (f.unit == default_unit->kind) {
      unit = default_unit;
    } else if (f.unit != UnitKind::none && (e.node->is_integer() || e.node->is_floating_point())) {
      d_.error(kat, fmt::format("'{}' is a {}: the unit _{} of '{}' does not apply; give its own "
                                "unit",
                                e.name, unit_kind_name(f.unit), default_unit->suffix, group));
      return std::nullopt;
    }
  }
  auto value = detail::convert_value(*e.node, *match, unit, e.name, file_, d_);
  if (!value) return std::nullopt;
  return Assignment{match->ref, std::move(*value), kat, e.name};
}

void StudyReader::read_table(const toml::table& t, const UnitSpelling* default_unit,
                             std::string_view group, bool allow_groups, SceneLayer& layer,
                             std::vector<AxisValue>* shown) {
  std::vector<Entry> entries;
  flatten(t, "", entries);
  std::map<std::string, Location> seen;
  auto add = [&](Assignment a) {
    auto [it, inserted] = seen.emplace(a.ref.path(), a.where);
    if (!inserted) {
      d_.error(a.where, fmt::format("'{}' sets {} again (first set at {}:{})", a.written,
                                    a.ref.path(), it->second.line, it->second.column));
      return;
    }
    layer.sets.push_back(std::move(a));
  };
  for (const Entry& e : entries) {
    if (const toml::table* sub = e.node->as_table()) {
      if (!allow_groups) {
        d_.error(locate(file_, e.key->source()),
                 fmt::format("'{}' is a table; expected a value", e.name));
        continue;
      }
      // A group of keys written together, like stress_MPa = {sigma_H = 13, sigma_h = 3}.
      const UnitSpelling* unit = group_unit(e.name);
      std::vector<Entry> members;
      flatten(*sub, "", members);
      for (const Entry& m : members) {
        if (m.node->is_table()) {
          d_.error(locate(file_, m.key->source()),
                   fmt::format("'{}' is a table; expected a value", m.name));
          continue;
        }
        if (auto a = read_one(m, unit, e.name)) add(std::move(*a));
      }
      if (shown != nullptr) shown->push_back({e.name, node_label(*sub), node_json(*sub)});
      continue;
    }
    if (auto a = read_one(e, default_unit, group)) add(std::move(*a));
    if (shown != nullptr) shown->push_back({e.name, node_label(*e.node), node_json(*e.node)});
  }
}

void StudyReader::read_scene_ref(const toml::node& node) {
  const Location at = locate(file_, node.source());
  if (!node.is_string()) {
    d_.error(at, fmt::format("'scene' expects a string (a preset or a .toml path), got {}",
                             node_type_name(node)));
    return;
  }
  const std::string ref = node.as_string()->get();
  if (find_preset(ref) != nullptr) {
    parts_.scene.preset = ref;
    parts_.scene.name = ref;
    parts_.scene.origin = at;
    have_scene_ = true;
    return;
  }
  const bool looks_like_path = ref.ends_with(".toml") || ref.find('/') != std::string::npos;
  if (!looks_like_path) {
    std::vector<std::string_view> names;
    for (const Preset& p : presets()) names.push_back(p.name);
    d_.error(at, unknown_message("preset", ref, names) + " (a scene file path ends in .toml)");
    return;
  }
  const std::filesystem::path path = base_dir_ / ref;
  std::error_code ec;
  std::ifstream in(path, std::ios::binary);
  if (!std::filesystem::is_regular_file(path, ec) || !in) {
    d_.error(at, fmt::format("cannot open scene file '{}' ({})", ref, path.string()));
    return;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  scene_text_ = ss.str();
  const std::string scene_file = path.lexically_normal().string();
  scene_root_ = detail::parse_toml(scene_text_, scene_file, d_);
  if (!scene_root_) return;
  parts_.scene.file = scene_file;
  parts_.scene.name = path.stem().string();
  detail::parse_scene_table(*scene_root_, scene_file, parts_.scene, d_);
  have_scene_ = true;
}

void StudyReader::read_study_table(const toml::node& node, const Location& at, Study& s) {
  const toml::table* t = node.as_table();
  if (t == nullptr) {
    d_.error(at, "'study' must be a table: write [study]");
    return;
  }
  parts_.study_at = locate(file_, t->source());
  bool scene_given = false;
  for (const auto& [k, v] : detail::in_file_order(*t)) {
    const std::string_view key = k->str();
    const Location kat = locate(file_, k->source());
    const Location vat = locate(file_, v->source());
    const toml::node* value = v;  // clang 14 cannot capture a structured binding
    auto want_string = [&]() -> std::optional<std::string> {
      if (!value->is_string()) {
        d_.error(vat, fmt::format("'{}' expects a string, got {}", key, node_type_name(*value)));
        return std::nullopt;
      }
      return value->as_string()->get();
    };
    if (key == "name") {
      auto name = want_string();
      if (!name) continue;
      name_given_ = true;
      if (!valid_study_name(*name)) {
        d_.error(vat, fmt::format("study name \"{}\" must be non-empty letters, digits, '-', '_' "
                                  "or '.'",
                                  *name));
        continue;
      }
      s.name = *name;
    } else if (key == "scene") {
      scene_given = true;
      if (v->is_string()) s.scene_ref = v->as_string()->get();
      read_scene_ref(*v);
    } else if (key == "fidelity") {
      auto name = want_string();
      if (!name) continue;
      if (find_fidelity(*name) == nullptr) {
        std::vector<std::string_view> names;
        for (const Fidelity& f : fidelities()) names.push_back(f.name);
        d_.error(vat, unknown_message("fidelity", *name, names));
        continue;
      }
      s.fidelity = *name;
    } else if (key == "description") {
      if (auto text = want_string()) s.description = *text;
    } else if (key == "seeds") {
      // Read in read(); checked here only for presence.
    } else {
      d_.error(kat, unknown_message("key", key, kStudyKeys, " in [study]"));
    }
  }
  if (!scene_given) {
    d_.error(parts_.study_at, "[study] has no 'scene': name a preset (zhou2008-lab, bonner-field) or "
                        "a scene file");
  }
}

void StudyReader::read_overrides(const toml::node& node) {
  const toml::table* t = node.as_table();
  if (t == nullptr) {
    d_.error(locate(file_, node.source()), "'overrides' must be a table: write [overrides]");
    return;
  }
  read_table(*t, nullptr, "", false, parts_.overrides, nullptr);
}

Study StudyReader::read(const toml::table& root, std::string_view text) {
  Study s;
  s.file = file_;
  s.source_text = std::string(text);
  s.name = std::filesystem::path(file_).stem().string();
  parts_.study_at = Location{file_, 1, 1};
  std::vector<std::int64_t>& seeds = parts_.seeds;
  std::vector<Location>& seed_at = parts_.seed_at;
  Location& seeds_at = parts_.seeds_at;
  seeds_at = Location{file_, 0, 0};
  const toml::node* study_node = root.get("study");
  if (study_node == nullptr) {
    d_.error(Location{file_, 1, 1}, "missing [study] table (with at least scene = ...)");
  } else {
    read_study_table(*study_node, locate(file_, study_node->source()), s);
    s.scene_text = scene_text_;
    if (!name_given_ && !valid_study_name(s.name)) {
      d_.error(parts_.study_at, fmt::format("the study takes its name from the file, \"{}\", which must be letters, "
                                      "digits, '-', '_' or '.': rename the file or set name = \"...\" in [study]",
                                      s.name));
    }
    if (const toml::table* st = study_node->as_table()) {
      if (const toml::node* sn = st->get("seeds")) {
        seeds_at = locate(file_, sn->source());
        const toml::array* arr = sn->as_array();
        if (arr == nullptr || arr->empty()) {
          d_.error(seeds_at, "'seeds' expects a non-empty array of integers, e.g. [1, 2, 3]");
        } else {
          std::set<std::int64_t> seen;
          for (const toml::node& e : *arr) {
            const Location eat = locate(file_, e.source());
            if (!e.is_integer() || e.as_integer()->get() < 0) {
              d_.error(eat, fmt::format("seeds are non-negative integers, got {}",
                                        e.is_integer() ? std::to_string(e.as_integer()->get())
                                                       : node_type_name(e)));
              continue;
            }
            if (!seen.insert(e.as_integer()->get()).second) {
              d_.error(eat, fmt::format("seed {} is listed twice", e.as_integer()->get()));
              continue;
            }
            seeds.push_back(e.as_integer()->get());
            seed_at.push_back(eat);
          }
        }
      }
    }
  }
  for (const auto& [k, v] : detail::in_file_order(root)) {
    const std::string_view key = k->str();
    const Location kat = locate(file_, k->source());
    if (key == "study") continue;
    if (key == "axes") {
      read_axes(*v);
    } else if (key == "linked") {
      read_linked(*v);
    } else if (key == "points") {
      read_points(*v, "points", parts_.points);
    } else if (key == "exclude") {
      read_points(*v, "exclude", parts_.excludes);
    } else if (key == "overrides") {
      read_overrides(*v);
    } else if (is_section_head(key)) {
      d_.error(kat, fmt::format("[{}] belongs in a scene file; in a study, set scene keys in "
                                "[overrides] (e.g. {}.KEY = ...)",
                                key, key));
    } else {
      d_.error(kat, unknown_message("table", key, kStudyTables));
    }
  }
  // Axes in file order, whether written in [axes] or as [[linked]].
  std::stable_sort(parts_.axes.begin(), parts_.axes.end(), [](const Axis& a, const Axis& b) {
    return std::tie(a.at.line, a.at.column) < std::tie(b.at.line, b.at.column);
  });
  check_axis_conflicts(parts_, d_);
  if (s.fidelity.empty()) {
    s.fidelity = parts_.scene.fidelity.empty() ? std::string(kDefaultFidelity) : parts_.scene.fidelity;
  }
  if (!fidelity_override_.empty()) s.fidelity = fidelity_override_;
  for (std::int64_t seed : seeds) s.seeds.push_back(static_cast<std::uint64_t>(seed));
  // Expansion needs a valid base; its own errors come in a second round.
  if (!d_.empty() || !have_scene_) return s;
  expand_study(s, parts_, d_);
  if (s.seeds.empty()) {
    for (const StudyPoint& p : s.points) {
      if (std::find(s.seeds.begin(), s.seeds.end(), p.seed) == s.seeds.end()) {
        s.seeds.push_back(p.seed);
      }
    }
  }
  return s;
}

}  // namespace fracmap::study::detail

namespace fracmap::study {

using detail::Diagnostics;
using detail::SceneSource;
using detail::StudyReader;

namespace {

bool is_study(const toml::table& root) {
  return std::any_of(detail::kStudyTables.begin(), detail::kStudyTables.end(),
                     [&](std::string_view k) { return root.contains(k); });
}

Study scene_as_study(const toml::table& root, std::string_view text, std::string_view file,
                     Diagnostics& d, std::string_view fidelity_override) {
  Study s;
  s.kind = InputKind::scene;
  s.file = file;
  s.source_text = std::string(text);
  SceneSource src;
  src.file = file;
  src.name = std::filesystem::path(file).stem().string();
  detail::parse_scene_table(root, file, src, d);
  if (!d.empty()) return s;
  s.name = src.name;
  s.scene_ref = src.preset;
  s.fidelity = src.fidelity.empty() ? std::string(kDefaultFidelity) : src.fidelity;
  if (!fidelity_override.empty()) s.fidelity = fidelity_override;
  StudyPoint p;
  p.scene = detail::resolve_scene(src, *find_fidelity(s.fidelity), {}, d);
  p.seed = p.scene.specimen.seed;
  p.canonical_json = canonical_json(p.scene, s.fidelity);
  p.run_id = run_id(p.canonical_json);
  s.seeds = {p.seed};
  s.points.push_back(std::move(p));
  return s;
}

}  // namespace

StudyPoint with_seed(const StudyPoint& p, std::uint64_t seed, std::string_view fidelity) {
  StudyPoint out = p;
  out.scene.specimen.seed = seed;
  out.seed = seed;
  out.canonical_json = canonical_json(out.scene, fidelity);
  out.run_id = run_id(out.canonical_json);
  return out;
}

Study load_study_text(std::string_view text, std::string_view file_name,
                      const std::filesystem::path& base_dir, std::string_view fidelity) {
  Diagnostics d;
  if (!fidelity.empty() && find_fidelity(fidelity) == nullptr) {
    std::vector<std::string> names;
    for (const Fidelity& f : fidelities()) names.emplace_back(f.name);
    d.error(Location{std::string(file_name), 0, 0},
            fmt::format("unknown fidelity '{}' (known: {})", fidelity, fmt::join(names, ", ")));
    d.throw_if_any();
  }
  auto root = detail::parse_toml(text, file_name, d);
  d.throw_if_any();
  if (root->empty()) {
    d.error(Location{std::string(file_name), 1, 1},
            "the file has no keys: a study needs a [study] table with scene = \"zhou2008-lab\" (or another "
            "preset or scene file) and [axes]; a scene file needs a preset or scene keys");
    d.throw_if_any();
  }
  Study s;
  if (is_study(*root)) {
    StudyReader reader(file_name, base_dir, d, fidelity);
    s = reader.read(*root, text);
  } else {
    s = scene_as_study(*root, text, file_name, d, fidelity);
  }
  d.throw_if_any();
  return s;
}

Study load_study(const std::filesystem::path& file, std::string_view fidelity) {
  std::error_code ec;
  std::ifstream in(file, std::ios::binary);
  if (!std::filesystem::is_regular_file(file, ec) || !in) {
    throw InputError({Diagnostic{Location{file.string(), 0, 0}, "cannot open file"}});
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : ".";
  return load_study_text(ss.str(), file.string(), dir, fidelity);
}

}  // namespace fracmap::study
