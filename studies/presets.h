#pragma once
// Named scenes (PHYSICS.md section 5) and named fidelity levels.
//
// A fidelity fills the fields it controls (resolution, mass and time
// scaling, injection damping, time-series cadence) in every field that
// neither the scene file nor the study sets; the rest is untouched.
#include <span>
#include <string_view>

#include "engine/scene.h"

namespace fracmap::study {

struct Preset {
  std::string_view name;
  std::string_view description;
  engine::Scene (*make)();
  std::string_view material;   // calibrated family (engine/materials.h), "" for none
};

std::span<const Preset> presets();
const Preset* find_preset(std::string_view name);

struct Fidelity {
  std::string_view name;
  std::string_view description;
  double particles;            // target disk count; 0 keeps the preset's own resolution
  double mass_scaling;         // numerics.mass_scaling
  double time_scale;           // numerics.time_scale
  double damping_injection;    // numerics.damping_injection
  double samples;              // time-series samples over the injection (sets the cadence)
};

std::span<const Fidelity> fidelities();
const Fidelity* find_fidelity(std::string_view name);
inline constexpr std::string_view kDefaultFidelity = "standard";

// Keys a fidelity fills (schema keys).
std::span<const std::string_view> fidelity_keys();

// Fills the fidelity's fields in s, except those named in `given`
// (schema keys already set by a scene file or study). With a material
// family and no material.* key given, the material becomes the family's
// calibrated set whose calibration resolution is nearest to the scene's
// r_min (micro-parameters are resolution dependent).
void apply_fidelity(const Fidelity& f, engine::Scene& s, std::span<const std::string_view> given,
                    std::string_view material_family = {});

}  // namespace fracmap::study
