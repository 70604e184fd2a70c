#pragma once
// Internal to fracmap::study: keys and units. A written key resolves to a
// scene field (scene_schema.h) and maybe a unit suffix; a TOML value for
// it converts to SI and is range-checked.
#include <optional>
#include <string_view>

#include <toml++/toml.h>

#include "studies/scene_schema.h"
#include "studies/toml_read.h"

namespace fracmap::study::detail {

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

}  // namespace fracmap::study::detail
