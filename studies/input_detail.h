#pragma once
// Internal to fracmap::study (not installed, not for other modules): the
// TOML-to-scene machinery shared by scene files and study files.
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "engine/scene.h"
#include "studies/diagnostics.h"
#include "studies/presets.h"
#include "studies/scene_schema.h"

namespace fracmap::study::detail {

class Diagnostics {
 public:
  void error(Location where, std::string message);
  bool empty() const { return list_.empty(); }
  std::size_t size() const { return list_.size(); }
  void throw_if_any() const;  // throws InputError sorted by file, line, column

 private:
  std::vector<Diagnostic> list_;
};

Location locate(std::string_view file, const toml::source_region& r);

// One value set on one field, in SI, with where it was written.
struct Assignment {
  FieldRef ref;
  Value value;
  Location where;
  std::string written;  // the key as written, for messages
};

// A set of assignments applied together (a scene file body, study overrides,
// the values of one point).
struct SceneLayer {
  std::optional<std::size_t> prefracture_count;  // set: the pre-fracture list is resized
  Location prefracture_at;
  std::vector<Assignment> sets;
};

struct KeyMatch {
  FieldRef ref;
  const UnitSpelling* unit = nullptr;  // from a key suffix such as _MPa
};

// Resolves a written key ("confinement.sigma_H_MPa", or with aliases also
// "theta_deg", "prefracture[1].alpha"). Reports unknown keys (with a
// suggestion) and bad unit suffixes at `at`.
std::optional<KeyMatch> resolve_key(std::string_view written, bool aliases, const Location& at,
                                    Diagnostics& d);

// Converts a TOML value for a field to SI and range-checks it.
// default_unit applies to plain numbers when the key has no suffix (the unit
// of a linked group such as stress_MPa).
std::optional<Value> convert_value(const toml::node& node, const KeyMatch& key,
                                   const UnitSpelling* default_unit, std::string_view shown,
                                   std::string_view file, Diagnostics& d,
                                   const Location* at_override = nullptr);

// Parses TOML; a syntax error becomes a located diagnostic.
std::optional<toml::table> parse_toml(std::string_view text, std::string_view file,
                                      Diagnostics& d);

// The entries of a table in the order they appear in the file (toml++ keeps
// tables sorted by key).
std::vector<std::pair<const toml::key*, const toml::node*>> in_file_order(const toml::table& t);

std::string node_type_name(const toml::node& n);
std::string node_label(const toml::node& n);  // value as written: 30, "30 deg", true
std::string node_json(const toml::node& n);   // compact JSON of a scalar or inline table

// A parsed scene file (or a bare preset), before resolution.
struct SceneSource {
  std::string file;      // "" for a preset named directly by a study
  std::string name;      // scene name: the name key, the preset, or the file stem
  std::string preset;    // "" = engine defaults
  std::string fidelity;  // "" = not given
  Location origin;       // where cross-field errors point when no key is involved
  SceneLayer layer;
};

// Reads the body of a scene file: preset, fidelity, name and the sections.
void parse_scene_table(const toml::table& root, std::string_view file, SceneSource& out,
                       Diagnostics& d);

// base preset -> scene file layer -> extra layers -> fidelity fills the
// fields no layer set -> cross-field checks. Errors go to d.
engine::Scene resolve_scene(const SceneSource& src, const Fidelity& fidelity,
                            std::span<const SceneLayer* const> extra, Diagnostics& d);

// Whether `a` (the SI value of an assignment) equals the field's value in s.
bool value_matches(const engine::Scene& s, const Assignment& a);

}  // namespace fracmap::study::detail
