#pragma once
// Scene files: TOML on top of a preset (`preset = "zhou2008-lab"`) or the
// engine defaults. Layout (every key is optional):
//
//   preset = "zhou2008-lab"   # base scene; absent: engine::Scene defaults
//   fidelity = "standard"     # used when no study names one
//   name = "my-scene"
//   [material] [specimen] [confinement] [borehole] [fluid] [injection]
//   [numerics] [outputs] [analysis]   # keys of studies/scene_schema.cpp
//   [[prefracture]]           # replaces the list; entry i overlays the
//                             # base's entry i (or the engine defaults)
//
// Numbers are SI unless a unit is given: `sigma_H_MPa = 13` or
// `sigma_H = "13 MPa"`. Every problem is reported; the API throws one
// InputError with all of them.
#include <filesystem>
#include <string_view>

#include "engine/scene.h"
#include "studies/diagnostics.h"

namespace fracmap::study {

// Loads and resolves a scene file. fidelity "" uses the file's own, else
// the default ("standard").
engine::Scene load_scene_file(const std::filesystem::path& file, std::string_view fidelity = "");

// The same from text; file_name is used in diagnostics.
engine::Scene load_scene_text(std::string_view text, std::string_view file_name,
                              std::string_view fidelity = "");

}  // namespace fracmap::study
