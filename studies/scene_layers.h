#pragma once
// Internal to fracmap::study: scene layers. A scene file's body, a study's
// overrides and one point's axis values are each a layer of assignments;
// resolving a scene applies them in order on a preset, fills the rest
// from the fidelity and runs the cross-field checks (scene_checks.h).
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "engine/scene.h"
#include "studies/keys.h"
#include "studies/presets.h"
#include "studies/scene_schema.h"
#include "studies/toml_read.h"

namespace fracmap::study::detail {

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
