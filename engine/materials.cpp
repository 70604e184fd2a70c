#include "engine/materials.h"

#include <array>

namespace fracmap::engine {

namespace {

// shear_ratio: tau_c/sigma_c, the same std/mean for both strengths.
Material micro(double modulus, double kappa, double strength, double strength_std,
               double shear_ratio = 1.0) {
  Material m;
  m.density = 2650.0;
  m.contact_modulus = m.bond_modulus = modulus;
  m.stiffness_ratio = m.bond_stiffness_ratio = kappa;
  m.friction = 0.5;
  m.bond_radius_ratio = 1.0;
  m.bond_tensile_mean = strength;
  m.bond_tensile_std = strength_std;
  m.bond_shear_mean = shear_ratio * strength;
  m.bond_shear_std = shear_ratio * strength_std;
  return m;
}

// Found by `fracmap calibrate` (docs/decisions/0003 and 0011), on their
// scene's own box (lab 0.3 m, field 500 m), as the mean of their
// calibration seeds (fast: 1-3; standard and paper: 1). The last argument
// of lab/fast and lab/standard is tau_c/sigma_c, raised towards the UCS
// target until UCS/T stopped growing (0017); lab/paper is not recalibrated.
const std::array<CalibratedMaterial, 5> kSets{{
    {"lab", "fast",
     micro(7.6493416609516277e9, 2.0, 1.9339554404817514e7, 3.8679191698176116e6, 1.4412450294664132),
     1.85e-3, 2.0, 0.30, 0.30, 8.3e9, 0.23, 6.4e6, 28.5e6, 8.300e9, 0.2264, 6.400e6, 22.27e6},
    {"lab", "standard",
     micro(6.9973894765334005e9, 2.0212773350217943, 2.0950077291989539e7, 4.1900071441823216e6,
           2.5466502038949335),
     1.015e-3, 2.0, 0.30, 0.30, 8.3e9, 0.23, 6.4e6, 28.5e6, 8.300e9, 0.2278, 6.400e6, 24.70e6},
    {"lab", "paper",
     micro(6.6585364980926685e9, 2.0, 2.2080836497494761e7, 4.4161575247191871e6), 0.614e-3,
     2.0, 0.30, 0.30, 8.3e9, 0.23, 6.4e6, 28.5e6, 8.300e9, 0.2256, 6.309e6, 23.95e6},
    {"field", "fast",
     micro(4.0157198730721306e10, 1.9907563753581974, 8.3150593339009518e6, 1.6630097501030231e6),
     3.51, 1.66, 500.0, 500.0, 44.4e9, 0.227, 4.6e6, 0.0, 44.17e9, 0.2241, 4.565e6, 11.2e6},
    {"field", "paper",
     micro(3.4629208788165138e10, 2.0137200000000002, 7.7495383898427887e6, 1.5499108534297501e6),
     1.633, 1.66, 500.0, 500.0, 44.4e9, 0.227, 4.6e6, 0.0, 44.40e9, 0.2267, 4.603e6, 12.56e6},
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
