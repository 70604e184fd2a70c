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
#include "studies/input_detail.h"
#include "studies/presets.h"

namespace fracmap::study {

namespace {

using detail::Assignment;
using detail::Diagnostics;
using detail::KeyMatch;
using detail::SceneLayer;
using detail::SceneSource;
using detail::locate;
using detail::node_json;
using detail::node_label;
using detail::node_type_name;

constexpr std::size_t kMaxPoints = kMaxStudyRuns;
constexpr std::int64_t kMaxRangeCount = 10'000;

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

struct AxisEntry {
  AxisValue shown;
  SceneLayer layer;
  Location at;
};

struct Axis {
  std::string name;
  Location at;
  std::vector<AxisEntry> entries;
};

// An extra point or an exclusion.
struct PointSpec {
  SceneLayer layer;
  std::vector<AxisValue> shown;
  Location at;
  std::size_t matches = 0;  // exclusions: product points removed
};

struct Entry {
  std::string name;
  const toml::key* key;
  const toml::node* node;
};

bool is_section_head(std::string_view s) {
  auto secs = sections();
  if (std::find(secs.begin(), secs.end(), s) != secs.end()) return true;
  return s.starts_with("prefracture[") && s.ends_with("]");
}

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

std::vector<std::string> to_strings(std::span<const std::string_view> v) {
  return {v.begin(), v.end()};
}

std::string unknown_message(std::string_view what, std::string_view key,
                            std::span<const std::string_view> valid, std::string_view where = "") {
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

class StudyReader {
 public:
  StudyReader(std::string_view file, std::filesystem::path base_dir, Diagnostics& d,
              std::string_view fidelity_override = {})
      : file_(file), base_dir_(std::move(base_dir)), d_(d), fidelity_override_(fidelity_override) {}

  Study read(const toml::table& root, std::string_view text);

 private:
  std::optional<Assignment> read_one(const Entry& e, const UnitSpelling* default_unit,
                                     std::string_view group);
  void read_table(const toml::table& t, const UnitSpelling* default_unit, std::string_view group,
                  bool allow_groups, SceneLayer& layer, std::vector<AxisValue>* shown);
  void read_study_table(const toml::node& node, const Location& at, Study& s);
  void read_scene_ref(const toml::node& node);
  void read_axes(const toml::node& node);
  void read_axis(const Entry& e);
  void read_range_axis(const Entry& e, const toml::table& spec);
  void read_linked(const toml::node& node);
  void read_points(const toml::node& node, std::string_view what, std::vector<PointSpec>& out);
  void read_overrides(const toml::node& node);
  void check_conflicts(const std::vector<std::int64_t>& seeds, const Location& seeds_at);
  void expand(Study& s, const std::vector<std::int64_t>& seeds,
              const std::vector<Location>& seed_at);

  std::string file_;
  std::filesystem::path base_dir_;
  Diagnostics& d_;
  SceneSource scene_;
  bool have_scene_ = false;
  std::string scene_text_;  // keeps a scene file's text alive while parsing
  bool name_given_ = false; // [study] name was set (else the file's stem names it)
  std::optional<toml::table> scene_root_;
  SceneLayer overrides_;
  std::vector<Axis> axes_;
  std::vector<PointSpec> points_;
  std::vector<PointSpec> excludes_;
  Location study_at_;
  std::string fidelity_override_;  // non-empty: replaces the file's fidelity
};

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
    scene_.preset = ref;
    scene_.name = ref;
    scene_.origin = at;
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
  scene_.file = scene_file;
  scene_.name = path.stem().string();
  detail::parse_scene_table(*scene_root_, scene_file, scene_, d_);
  have_scene_ = true;
}

void StudyReader::read_study_table(const toml::node& node, const Location& at, Study& s) {
  const toml::table* t = node.as_table();
  if (t == nullptr) {
    d_.error(at, "'study' must be a table: write [study]");
    return;
  }
  study_at_ = locate(file_, t->source());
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
    d_.error(study_at_, "[study] has no 'scene': name a preset (zhou2008-lab, bonner-field) or "
                        "a scene file");
  }
}

void StudyReader::read_overrides(const toml::node& node) {
  const toml::table* t = node.as_table();
  if (t == nullptr) {
    d_.error(locate(file_, node.source()), "'overrides' must be a table: write [overrides]");
    return;
  }
  read_table(*t, nullptr, "", false, overrides_, nullptr);
}

void StudyReader::read_range_axis(const Entry& e, const toml::table& spec) {
  const Location at = locate(file_, spec.source());
  const Location kat = locate(file_, e.key->source());
  auto match = detail::resolve_key(e.name, true, kat, d_);
  std::optional<std::string> kind;
  const toml::array* args = nullptr;
  for (const auto& [k, v] : detail::in_file_order(spec)) {
    const std::string_view key = k->str();
    if (key != "linspace" && key != "logspace") {
      constexpr std::array<std::string_view, 2> valid{"linspace", "logspace"};
      d_.error(locate(file_, k->source()), unknown_message("range", key, valid));
      return;
    }
    if (kind) {
      d_.error(locate(file_, k->source()), "a range takes one of linspace or logspace");
      return;
    }
    kind = std::string(key);
    args = v->as_array();
    if (args == nullptr || args->size() != 3) {
      d_.error(locate(file_, v->source()),
               fmt::format("{} expects [start, stop, count]", key));
      return;
    }
  }
  if (!kind) {
    d_.error(at, fmt::format("axis '{}' is a table: expected {{linspace = [start, stop, count]}} "
                             "or {{logspace = [...]}}",
                             e.name));
    return;
  }
  auto number = [&](const toml::node& n) -> std::optional<double> {
    if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
    if (n.is_floating_point() && std::isfinite(n.as_floating_point()->get())) {
      return n.as_floating_point()->get();
    }
    d_.error(locate(file_, n.source()),
             fmt::format("{} bounds must be finite numbers, got {}", *kind, node_type_name(n)));
    return std::nullopt;
  };
  auto start = number((*args)[0]);
  auto stop = number((*args)[1]);
  const toml::node& count_node = (*args)[2];
  const toml::value<std::int64_t>* count_value = count_node.as_integer();
  std::optional<std::int64_t> count;
  if (count_value == nullptr || count_value->get() < 1 || count_value->get() > kMaxRangeCount) {
    d_.error(locate(file_, count_node.source()),
             fmt::format("{} count must be an integer from 1 to {}", *kind, kMaxRangeCount));
  } else {
    count = count_value->get();
  }
  if (!match || !start || !stop || !count) return;
  if (match->ref.field->kind != ValueKind::number) {
    d_.error(kat, fmt::format("'{}' is not a number field; ranges need one", e.name));
    return;
  }
  Axis axis{e.name, kat, {}};
  const auto n = static_cast<std::size_t>(*count);
  for (std::size_t i = 0; i < n; ++i) {
    // Endpoints exact; interior points from the start.
    const double u = n == 1 ? *start
                     : i + 1 == n
                         ? *stop
                         : *start + (*stop - *start) * static_cast<double>(i) /
                                        static_cast<double>(n - 1);
    const double x = *kind == "logspace" ? std::pow(10.0, u) : u;
    toml::value<double> node(x);
    auto value = detail::convert_value(node, *match, nullptr, e.name, file_, d_, &at);
    if (!value) return;
    AxisEntry entry;
    entry.shown = {e.name, format_double(x), format_double(x)};
    entry.at = at;
    entry.layer.sets.push_back(Assignment{match->ref, std::move(*value), at, e.name});
    axis.entries.push_back(std::move(entry));
  }
  axes_.push_back(std::move(axis));
}

void StudyReader::read_axis(const Entry& e) {
  const Location kat = locate(file_, e.key->source());
  if (const toml::table* spec = e.node->as_table()) {
    read_range_axis(e, *spec);
    return;
  }
  const toml::array* arr = e.node->as_array();
  if (arr == nullptr) {
    d_.error(locate(file_, e.node->source()),
             fmt::format("axis '{}' must be an array of values, an array of tables (linked keys) "
                         "or {{linspace = [start, stop, count]}}",
                         e.name));
    return;
  }
  if (arr->empty()) {
    d_.error(locate(file_, e.node->source()), fmt::format("axis '{}' has no values", e.name));
    return;
  }
  const bool tables = arr->get(0)->is_table();
  Axis axis{e.name, kat, {}};
  std::optional<KeyMatch> match;
  if (!tables) {
    match = detail::resolve_key(e.name, true, kat, d_);
    if (!match) return;
  }
  const UnitSpelling* unit = tables ? group_unit(e.name) : nullptr;
  std::vector<std::string> first_keys;
  std::map<std::vector<std::pair<std::string, Value>>, std::size_t> seen_values;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& v = *arr->get(i);
    const Location vat = locate(file_, v.source());
    if (v.is_table() != tables) {
      d_.error(vat, fmt::format("axis '{}' mixes tables and plain values", e.name));
      continue;
    }
    AxisEntry entry;
    entry.at = vat;
    entry.shown = {e.name, node_label(v), node_json(v)};
    if (tables) {
      const std::size_t before = d_.size();
      read_table(*v.as_table(), unit, e.name, false, entry.layer, nullptr);
      if (d_.size() != before) continue;
      std::vector<std::string> keys;
      for (const Assignment& a : entry.layer.sets) keys.push_back(a.ref.path());
      std::sort(keys.begin(), keys.end());
      if (i == 0 || first_keys.empty()) {
        first_keys = keys;
      } else if (keys != first_keys) {
        auto join = [](const std::vector<std::string>& ks) {
          std::string s;
          for (const auto& k : ks) s += (s.empty() ? "" : ", ") + k;
          return s;
        };
        d_.error(vat, fmt::format("mismatched linked axis '{}': this entry sets {{{}}} but the "
                                  "first sets {{{}}}",
                                  e.name, join(keys), join(first_keys)));
        continue;
      }
    } else {
      auto value = detail::convert_value(v, *match, nullptr, e.name, file_, d_);
      if (!value) continue;
      entry.layer.sets.push_back(Assignment{match->ref, std::move(*value), vat, e.name});
    }
    // Two entries that set the same values would give the same run twice.
    // Looked up in an ordered index, so 10^5 values cost n log n, not n^2.
    std::vector<std::pair<std::string, Value>> key;
    for (const Assignment& a : entry.layer.sets) key.emplace_back(a.ref.path(), a.value);
    auto [it, fresh] = seen_values.emplace(std::move(key), axis.entries.size());
    if (!fresh) {
      const AxisEntry& other = axis.entries[it->second];
      d_.error(vat, fmt::format("axis '{}': duplicate value {} (also at {}:{})", e.name,
                                entry.shown.label, other.at.line, other.at.column));
      continue;
    }
    axis.entries.push_back(std::move(entry));
  }
  axes_.push_back(std::move(axis));
}

void StudyReader::read_axes(const toml::node& node) {
  const toml::table* t = node.as_table();
  if (t == nullptr) {
    d_.error(locate(file_, node.source()), "'axes' must be a table: write [axes]");
    return;
  }
  std::vector<Entry> entries;
  flatten(*t, "", entries);
  for (const Entry& e : entries) read_axis(e);
}

void StudyReader::read_linked(const toml::node& node) {
  const toml::array* arr = node.as_array();
  if (arr == nullptr) {
    d_.error(locate(file_, node.source()), "'linked' must be an array of tables: write [[linked]]");
    return;
  }
  for (const toml::node& item : *arr) {
    const toml::table* t = item.as_table();
    const Location at = locate(file_, item.source());
    if (t == nullptr) {
      d_.error(at, "[[linked]] entries must be tables");
      continue;
    }
    std::string name;
    const toml::array* keys = nullptr;
    const toml::array* rows = nullptr;
    bool ok = true;
    for (const auto& [k, v] : detail::in_file_order(*t)) {
      const std::string_view key = k->str();
      const Location vat = locate(file_, v->source());
      if (key == "name") {
        if (!v->is_string()) {
          d_.error(vat, fmt::format("'name' expects a string, got {}", node_type_name(*v)));
          ok = false;
        } else {
          name = v->as_string()->get();
        }
      } else if (key == "keys") {
        keys = v->as_array();
        if (keys == nullptr || keys->empty()) {
          d_.error(vat, "'keys' expects a non-empty array of key names");
          ok = false;
        }
      } else if (key == "values") {
        rows = v->as_array();
        if (rows == nullptr || rows->empty()) {
          d_.error(vat, "'values' expects a non-empty array of rows, e.g. [[13, 3], [10, 3]]");
          ok = false;
        }
      } else {
        constexpr std::array<std::string_view, 3> valid{"name", "keys", "values"};
        d_.error(locate(file_, k->source()), unknown_message("key", key, valid, " in [[linked]]"));
        ok = false;
      }
    }
    if (ok && keys == nullptr) {
      d_.error(at, "[[linked]] needs 'keys'");
      ok = false;
    }
    if (ok && rows == nullptr) {
      d_.error(at, "[[linked]] needs 'values'");
      ok = false;
    }
    if (!ok) continue;
    std::vector<std::optional<KeyMatch>> matches;
    std::vector<std::string> written;
    std::set<std::string> paths;
    for (const toml::node& kn : *keys) {
      const Location kat = locate(file_, kn.source());
      if (!kn.is_string()) {
        d_.error(kat, fmt::format("'keys' entries are key names, got {}", node_type_name(kn)));
        ok = false;
        continue;
      }
      written.push_back(kn.as_string()->get());
      auto m = detail::resolve_key(written.back(), true, kat, d_);
      if (m && !paths.insert(m->ref.path()).second) {
        d_.error(kat, fmt::format("'{}' is listed twice in this linked axis", written.back()));
        ok = false;
      }
      if (!m) ok = false;
      matches.push_back(m);
    }
    if (!ok) continue;
    if (name.empty()) {
      for (const auto& w : written) name += (name.empty() ? "" : "+") + w;
    }
    Axis axis{name, at, {}};
    for (const toml::node& row : *rows) {
      const Location rat = locate(file_, row.source());
      const toml::array* cells = row.as_array();
      if (cells == nullptr) {
        d_.error(rat, fmt::format("linked axis '{}': each row is an array of {} values", name,
                                  matches.size()));
        continue;
      }
      if (cells->size() != matches.size()) {
        d_.error(rat, fmt::format("mismatched linked axis '{}': row has {} values but keys has {}",
                                  name, cells->size(), matches.size()));
        continue;
      }
      AxisEntry entry;
      entry.at = rat;
      std::string label;
      std::string json = "{";
      bool row_ok = true;
      for (std::size_t j = 0; j < cells->size(); ++j) {
        const toml::node& cell = *cells->get(j);
        auto value = detail::convert_value(cell, *matches[j], nullptr, written[j], file_, d_);
        if (!value) {
          row_ok = false;
          continue;
        }
        entry.layer.sets.push_back(
            Assignment{matches[j]->ref, std::move(*value), locate(file_, cell.source()), written[j]});
        label += fmt::format("{}{}={}", label.empty() ? "" : " ", written[j], node_label(cell));
        json += fmt::format("{}{}:{}", j == 0 ? "" : ",", json_quote(written[j]), node_json(cell));
      }
      if (!row_ok) continue;
      entry.shown = {name, label, json + "}"};
      axis.entries.push_back(std::move(entry));
    }
    axes_.push_back(std::move(axis));
  }
}

void StudyReader::read_points(const toml::node& node, std::string_view what,
                              std::vector<PointSpec>& out) {
  const toml::array* arr = node.as_array();
  if (arr == nullptr) {
    d_.error(locate(file_, node.source()),
             fmt::format("'{}' must be an array of tables: write [[{}]]", what, what));
    return;
  }
  for (const toml::node& item : *arr) {
    PointSpec p;
    p.at = locate(file_, item.source());
    const toml::table* t = item.as_table();
    if (t == nullptr) {
      d_.error(p.at, fmt::format("[[{}]] entries must be tables", what));
      continue;
    }
    if (t->empty()) {
      d_.error(p.at, fmt::format("[[{}]] entry sets no keys", what));
      continue;
    }
    read_table(*t, nullptr, "", true, p.layer, &p.shown);
    out.push_back(std::move(p));
  }
}

// Each field may move with one axis only, and not also be fixed by an override.
void StudyReader::check_conflicts(const std::vector<std::int64_t>& seeds,
                                  const Location& seeds_at) {
  std::map<std::string, std::string> owner;  // field path -> axis name
  for (const Axis& axis : axes_) {
    std::set<std::string> mine;
    for (const AxisEntry& entry : axis.entries) {
      for (const Assignment& a : entry.layer.sets) mine.insert(a.ref.path());
    }
    for (const std::string& path : mine) {
      auto [it, inserted] = owner.emplace(path, axis.name);
      if (!inserted) {
        d_.error(axis.at, fmt::format("axis '{}' moves {}, which axis '{}' already moves",
                                      axis.name, path, it->second));
      }
      if (path == "specimen.seed" && !seeds.empty()) {
        d_.error(axis.at, fmt::format("axis '{}' moves the seed; use [study] seeds (at {}:{}) "
                                      "instead",
                                      axis.name, seeds_at.line, seeds_at.column));
      }
    }
  }
  for (const Assignment& a : overrides_.sets) {
    auto it = owner.find(a.ref.path());
    if (it != owner.end()) {
      d_.error(a.where, fmt::format("override '{}' sets {}, which axis '{}' moves", a.written,
                                    a.ref.path(), it->second));
    }
    if (a.ref.path() == "specimen.seed" && !seeds.empty()) {
      d_.error(a.where, "the seed is set by [study] seeds; remove this override");
    }
  }
}

void StudyReader::expand(Study& s, const std::vector<std::int64_t>& seeds,
                         const std::vector<Location>& seed_at) {
  const Fidelity& fidelity = *find_fidelity(s.fidelity);
  std::size_t total = 1;
  for (const Axis& axis : axes_) {
    s.axes.push_back(axis.name);
    if (axis.entries.empty()) return;
    if (total > kMaxPoints / axis.entries.size()) {
      d_.error(axis.at, fmt::format("the study expands to more than {} points", kMaxPoints));
      return;
    }
    total *= axis.entries.size();
  }
  if (total * std::max<std::size_t>(seeds.size(), 1) > kMaxPoints) {
    d_.error(study_at_, fmt::format("the study expands to more than {} runs", kMaxPoints));
    return;
  }
  std::vector<std::optional<SceneLayer>> seed_layers;
  const FieldRef seed_ref{find_field("specimen.seed"), std::nullopt};
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    SceneLayer layer;
    layer.sets.push_back(Assignment{seed_ref, Value{seeds[i]}, seed_at[i], "seeds"});
    seed_layers.emplace_back(std::move(layer));
  }
  if (seed_layers.empty()) seed_layers.emplace_back(std::nullopt);

  bool resolve_failed = false;
  // Cells by the run id of the scene at seed 0: points that differ only in
  // the seed (the seeds list, or an axis or extra point moving it) share one.
  std::map<std::string, std::size_t> cell_of;
  auto add_point = [&](std::vector<const SceneLayer*> layers, std::vector<AxisValue> values,
                       bool extra, bool check_exclusions) {
    for (const auto& seed_layer : seed_layers) {
      std::vector<const SceneLayer*> all = layers;
      if (seed_layer) all.push_back(&*seed_layer);
      const std::size_t before = d_.size();
      engine::Scene scene = detail::resolve_scene(scene_, fidelity, all, d_);
      if (d_.size() != before) {
        resolve_failed = true;
        continue;
      }
      if (check_exclusions) {
        bool excluded = false;
        for (PointSpec& ex : excludes_) {
          const bool hit = std::all_of(ex.layer.sets.begin(), ex.layer.sets.end(),
                                       [&](const Assignment& a) {
                                         return detail::value_matches(scene, a);
                                       });
          if (hit) {
            ++ex.matches;
            excluded = true;
          }
        }
        if (excluded) continue;
      }
      StudyPoint p;
      p.index = s.points.size();
      engine::Scene seedless = scene;
      seedless.specimen.seed = 0;
      p.cell = cell_of.emplace(run_id(canonical_json(seedless, s.fidelity)), cell_of.size())
                   .first->second;
      p.values = values;
      p.extra = extra;
      p.seed = scene.specimen.seed;
      p.canonical_json = canonical_json(scene, s.fidelity);
      p.run_id = run_id(p.canonical_json);
      p.scene = std::move(scene);
      s.points.push_back(std::move(p));
    }
  };

  std::vector<std::size_t> idx(axes_.size(), 0);
  for (std::size_t n = 0; n < total; ++n) {
    // Decode n with the last axis varying fastest.
    std::size_t rest = n;
    for (std::size_t a = axes_.size(); a-- > 0;) {
      idx[a] = rest % axes_[a].entries.size();
      rest /= axes_[a].entries.size();
    }
    std::vector<const SceneLayer*> layers{&overrides_};
    std::vector<AxisValue> values;
    for (std::size_t a = 0; a < axes_.size(); ++a) {
      layers.push_back(&axes_[a].entries[idx[a]].layer);
      values.push_back(axes_[a].entries[idx[a]].shown);
    }
    add_point(std::move(layers), std::move(values), false, true);
  }
  for (const PointSpec& ex : excludes_) {
    if (ex.matches == 0 && !resolve_failed) {
      d_.error(ex.at, "this exclusion matches no point of the product");
    }
  }
  const std::size_t product_points = s.points.size();
  std::vector<std::size_t> extra_start;
  for (const PointSpec& p : points_) {
    extra_start.push_back(s.points.size());
    add_point({&overrides_, &p.layer}, p.shown, true, false);
  }
  if (resolve_failed) return;  // duplicates would only echo those errors
  if (s.points.empty()) {
    // Every product point excluded and no extra point: nothing to run.
    d_.error(excludes_.empty() ? study_at_ : excludes_.front().at,
             "the study has no points: its exclusions remove every point of the product; "
             "drop an [[exclude]] table or add [[points]]");
    return;
  }
  // The same scene twice would be one run listed twice.
  std::map<std::string, std::size_t> by_id;
  for (const StudyPoint& p : s.points) {
    auto [it, inserted] = by_id.emplace(p.run_id, p.index);
    if (inserted) continue;
    Location at = study_at_;
    if (p.index >= product_points) {
      const auto k = static_cast<std::size_t>(
          std::upper_bound(extra_start.begin(), extra_start.end(), p.index) -
          extra_start.begin() - 1);
      at = points_[k].at;
    }
    d_.error(at, fmt::format("point {} resolves to the same scene as point {} (run {})", p.index,
                             it->second, p.run_id));
  }
}

Study StudyReader::read(const toml::table& root, std::string_view text) {
  Study s;
  s.file = file_;
  s.source_text = std::string(text);
  s.name = std::filesystem::path(file_).stem().string();
  study_at_ = Location{file_, 1, 1};
  std::vector<std::int64_t> seeds;
  std::vector<Location> seed_at;
  Location seeds_at{file_, 0, 0};
  const toml::node* study_node = root.get("study");
  if (study_node == nullptr) {
    d_.error(Location{file_, 1, 1}, "missing [study] table (with at least scene = ...)");
  } else {
    read_study_table(*study_node, locate(file_, study_node->source()), s);
    if (!name_given_ && !valid_study_name(s.name)) {
      d_.error(study_at_, fmt::format("the study takes its name from the file, \"{}\", which must be letters, "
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
      read_points(*v, "points", points_);
    } else if (key == "exclude") {
      read_points(*v, "exclude", excludes_);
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
  std::stable_sort(axes_.begin(), axes_.end(), [](const Axis& a, const Axis& b) {
    return std::tie(a.at.line, a.at.column) < std::tie(b.at.line, b.at.column);
  });
  check_conflicts(seeds, seeds_at);
  if (s.fidelity.empty()) {
    s.fidelity = scene_.fidelity.empty() ? std::string(kDefaultFidelity) : scene_.fidelity;
  }
  if (!fidelity_override_.empty()) s.fidelity = fidelity_override_;
  for (std::int64_t seed : seeds) s.seeds.push_back(static_cast<std::uint64_t>(seed));
  // Expansion needs a valid base; its own errors come in a second round.
  if (!d_.empty() || !have_scene_) return s;
  expand(s, seeds, seed_at);
  if (s.seeds.empty()) {
    for (const StudyPoint& p : s.points) {
      if (std::find(s.seeds.begin(), s.seeds.end(), p.seed) == s.seeds.end()) {
        s.seeds.push_back(p.seed);
      }
    }
  }
  return s;
}

bool is_study(const toml::table& root) {
  return std::any_of(kStudyTables.begin(), kStudyTables.end(),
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
