#pragma once
// Calibrated micro-parameter sets shipped with fracmap, one per (material,
// fidelity). Each was found by `fracmap calibrate` on the lab specimen it
// names (same resolution as the fidelity, seed 1) and lists what the
// virtual tests achieved there; docs/decisions/0003-calibration.md records
// the commands.
#include <span>
#include <string_view>

#include "engine/scene.h"

namespace fracmap::engine {

struct CalibratedMaterial {
  std::string_view material;   // "lab" (Zhou 2008 cement-sand) or "field" (tight-gas sand)
  std::string_view fidelity;   // "fast", "standard", "paper"
  Material micro;              // the micro-parameters
  double radius_min;           // m, resolution of the fidelity
  double radius_ratio;         // -, r_g
  double lab_width, lab_height;// m, calibration specimen
  // Targets and achieved macro properties on the calibration specimen
  // (the mean over its calibration seeds). target_ucs 0: unknown, and the
  // calibration leaves tau_c/sigma_c as it is (docs/decisions/0017).
  double target_E, target_nu, target_T, target_ucs;  // Pa, -, Pa, Pa
  double E, nu, T, ucs;                              // Pa, -, Pa, Pa
};

// All shipped sets.
std::span<const CalibratedMaterial> calibrated_materials();

// The set for (material, fidelity), or nullptr.
const CalibratedMaterial* find_calibrated(std::string_view material, std::string_view fidelity);

}  // namespace fracmap::engine
