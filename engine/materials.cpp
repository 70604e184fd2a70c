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
const std::array<CalibratedMaterial, 5> kSets{{
    {"lab", "fast", micro(8.0255e9, 2.0, 2.3332e7, 4.66641e6), 1.85e-3, 2.0, 0.15, 0.30,
     8.3e9, 0.23, 6.4e6, 8.302e9, 0.2261, 6.42e6, 22.55e6},
    {"lab", "standard", micro(8.26237e9, 1.81841, 2.51979e7, 5.03957e6), 1.015e-3, 2.0, 0.075,
     0.15, 8.3e9, 0.23, 6.4e6, 8.334e9, 0.2301, 6.486e6, 26.18e6},
    {"lab", "paper", micro(8.69565e9, 2.0, 2.25896e7, 4.51791e6), 0.614e-3, 2.0, 0.05, 0.10,
     8.3e9, 0.23, 6.4e6, 8.299e9, 0.2283, 6.476e6, 19.89e6},
    {"field", "fast", micro(3.86296e10, 1.79287, 7.85671e6, 1.57134e6), 3.51, 1.66, 250.0, 500.0,
     44.4e9, 0.227, 4.6e6, 44.40e9, 0.2253, 4.502e6, 9.628e6},
    {"field", "paper", micro(4.33097e10, 2.01372, 9.76178e6, 1.95236e6), 1.633, 1.66, 100.0,
     200.0, 44.4e9, 0.227, 4.6e6, 44.19e9, 0.2227, 4.736e6, 9.057e6},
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
