#pragma once
// The single source of truth for every user-settable key of engine::Scene:
// its dotted key as written in scene files, value kind, unit category, valid
// range (SI), description, and accessors. Loading, validation, canonical
// form and documentation all iterate this table, so a field added here is
// handled everywhere at once.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "engine/scene.h"
#include "studies/units.h"

namespace fracmap::study {

enum class ValueKind { number, integer, boolean, string, enumeration, number_array };

// A value in SI. number_array fields hold std::vector<double>.
using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<double>>;

// Inclusive or open bounds, in SI.
struct Range {
  double min;
  double max;
  bool min_open = false;
  bool max_open = false;
  bool contains(double v) const;  // false for NaN and infinities
  std::string describe(UnitKind unit) const;  // e.g. "[0, 1e+10] Pa"
};

enum class FieldScope { scene, prefracture };

struct FieldSpec {
  std::string_view key;          // dotted file key, e.g. "confinement.sigma_H"
  std::string_view engine_path;  // engine::Scene member path, used by the canonical JSON
  ValueKind kind;
  UnitKind unit;
  Range range;
  std::string_view description;
  std::span<const std::string_view> choices;  // enumeration only
  bool identity;  // part of the run id (false: threads, which never change results)
  FieldScope scope;
  // index selects the pre-fracture for FieldScope::prefracture (ignored otherwise).
  Value (*get)(const engine::Scene&, std::size_t index);
  void (*set)(engine::Scene&, std::size_t index, const Value&);
  // In the run id only when its value differs from the engine's default (a
  // field added after runs were stored: at the default the canonical JSON,
  // so every earlier run id, stays as it was).
  bool identity_when_set = false;

  std::string_view section() const;  // "confinement"
  std::string_view name() const;     // "sigma_H"
};

// All fields, sorted by key.
std::span<const FieldSpec> scene_fields();
// Lookup by full dotted key ("prefracture.theta" for pre-fracture fields).
const FieldSpec* find_field(std::string_view key);
// Section names in file order: material, specimen, confinement, borehole,
// prefracture, fluid, injection, numerics, outputs.
std::span<const std::string_view> sections();

// Short names accepted wherever a study names a key (axes, points,
// exclusions, overrides). See studies/README.md for the table.
struct Alias {
  std::string_view alias;
  std::string_view key;  // dotted key; pre-fracture keys mean prefracture[0]
};
std::span<const Alias> aliases();

// A key resolved to a field and, for pre-fracture fields, an index.
struct FieldRef {
  const FieldSpec* field = nullptr;
  std::optional<std::size_t> index;  // prefracture[i]; nullopt: not given (means 0)
  std::string path() const;          // "confinement.sigma_H", "prefracture[1].theta"
  bool operator==(const FieldRef& o) const;
};

std::string_view value_kind_name(ValueKind kind);

// Levenshtein distance, for did-you-mean suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);
// The closest candidate within a small distance, or "".
std::string suggest(std::string_view word, std::span<const std::string> candidates);

// Disks expected in the specimen box: solid area over the mean disk area
// (radii uniform in [r_min, r_g*r_min]). Used by fidelity levels and to
// order runs by expected cost.
double estimated_particle_count(const engine::SpecimenSpec& spec);
// radius_min that gives about `particles` disks in the box.
double radius_min_for_count(const engine::SpecimenSpec& spec, double particles);

}  // namespace fracmap::study
