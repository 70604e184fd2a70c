#include "engine/materials.h"

#include <array>

namespace fracmap::engine {

namespace {

Material micro(double modulus, double kappa, double strength, double strength_std) {
  Material m;
  m.density = 2650.0;
  m.contact_modulus = m.bond_modulus = modulus;
  m.stiffness_ratio = m.bond_stiffness_ratio = kappa;
  m.friction = 0.5;
  m.bond_radius_ratio = 1.0;
  m.bond_tensile_mean = m.bond_shear_mean = strength;
  m.bond_tensile_std = m.bond_shear_std = strength_std;
  return m;
}

// Found by `fracmap calibrate` (see docs/decisions/0003-calibration.md).
const std::array<CalibratedMaterial, 1> kSets{{
    {"lab", "fast", micro(8.0255e9, 2.0, 2.3332e7, 4.66641e6), 1.85e-3, 2.0, 0.15, 0.30,
     8.3e9, 0.23, 6.4e6, 8.302e9, 0.2261, 6.42e6, 22.55e6},
}};

}  // namespace

std::span<const CalibratedMaterial> calibrated_materials() { return kSets; }

const CalibratedMaterial* find_calibrated(std::string_view material, std::string_view fidelity) {
  for (const CalibratedMaterial& c : kSets) {
    if (c.material == material && c.fidelity == fidelity) return &c;
  }
  return nullptr;
}

}  // namespace fracmap::engine
