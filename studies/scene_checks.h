#pragma once
// Internal to fracmap::study: the cross-field checks of a resolved scene
// (what no single field's range can say: sigma_H >= sigma_h, the borehole
// fits, the particle count is sane, ...).
#include <map>
#include <string>

#include "engine/scene.h"
#include "studies/toml_read.h"

namespace fracmap::study::detail {

// Each error is located at the key that set one of the fields involved
// (set_at: field key -> where it was set), else at `origin`.
void check_scene(const engine::Scene& s, const std::map<std::string, Location>& set_at,
                 const Location& origin, Diagnostics& d);

}  // namespace fracmap::study::detail
