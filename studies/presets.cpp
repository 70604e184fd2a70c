#include "studies/presets.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "engine/materials.h"
#include "studies/scene_schema.h"

namespace fracmap::study {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMilliDarcy = 9.869233e-16;  // m^2

// Laboratory block test on cement-sand, 300 mm x 300 mm (PHYSICS.md 5).
engine::Scene zhou2008_lab() {
  engine::Scene s;
  s.name = "zhou2008-lab";
  // Calibrated micro-parameters (targets E 8.3 GPa, nu 0.23, T 6.4 MPa;
  // engine/materials.cpp); apply_fidelity picks the set calibrated at the
  // scene's resolution.
  s.material = engine::find_calibrated("lab", "fast")->micro;
  s.specimen.width = 0.3;
  s.specimen.height = 0.3;
  s.specimen.radius_ratio = 2.0;
  s.specimen.porosity = 0.16;
  // Paper resolution: 27,379 disks (mean radius ~0.92 mm); fidelities
  // other than "paper" replace it.
  s.specimen.radius_min = 0.614e-3;
  s.thickness = 1.0;
  s.sigma_H = 10.0e6;
  s.sigma_h = 5.0e6;
  // 10 mm (a 20 mm lab borehole): ~5 grains across at paper resolution,
  // ~2 at fast; a hole of one or two grains breaks down at the bond
  // strength, not the rock's (docs/fidelity.md).
  s.borehole_radius = 10.0e-3;
  engine::PreFracture pf;
  pf.theta = 60 * kDeg;  // the matrix moves it (30, 60, 90 deg)
  pf.distance = 40.0e-3;
  pf.half_length = 40.0e-3;
  pf.thickness = 5.0e-3;
  pf.strength_ratio = 0.5;
  pf.aperture_ratio = 2.0;
  s.prefractures = {pf};
  s.inject = true;
  s.fluid.viscosity = 0.135;
  s.fluid.bulk_modulus = 10.0e9;
  // The laboratory value the reference specified (PHYSICS.md 5); its loaded
  // result, 0.021 md, is what the confined network gives (labtest --test permeability).
  s.fluid.permeability = 0.1 * kMilliDarcy;
  // Clamped at 0: with suction the standard laboratory scenes overlapped
  // without bound where a slipping band dilated (decision 0015).
  s.fluid.cavitation = true;
  s.injection.mode = engine::InjectionMode::rate;
  s.injection.rate = 1.0e-6;
  s.injection.duration = 3.0;
  s.outputs.snapshot_times = {1.0, 2.0, 3.0};
  return s;
}

// Field slice of a tight-gas sand at ~3974 m, 500 m x 500 m (PHYSICS.md 5).
engine::Scene bonner_field() {
  engine::Scene s;
  s.name = "bonner-field";
  // Calibrated micro-parameters (targets E 44.4 GPa, nu 0.227, T 4.6 MPa).
  s.material = engine::find_calibrated("field", "fast")->micro;
  s.specimen.width = 500.0;
  s.specimen.height = 500.0;
  s.specimen.radius_ratio = 1.66;
  s.specimen.porosity = 0.16;
  // Paper resolution: 13,880 disks (mean radius ~2.2 m).
  s.specimen.radius_min = 1.633;
  s.thickness = 1.0;
  s.sigma_H = 9.6e6;
  s.sigma_h = 6.3e6;
  // 6 m: the wellbore is far below the grain size, so the model borehole is
  // a few grains across (an assumption of the model, not the field value).
  s.borehole_radius = 6.0;
  engine::PreFracture fault;
  fault.theta = 60 * kDeg;
  fault.distance = 50.0;
  fault.half_length = 43.0;
  fault.thickness = 5.7;
  fault.strength_ratio = 0.5;
  fault.aperture_ratio = 4.0;
  s.prefractures = {fault};
  s.inject = true;
  s.fluid.viscosity = 1.0e-3;
  s.fluid.bulk_modulus = 2.0e9;
  s.fluid.permeability = 0.043 * kMilliDarcy;
  s.fluid.cavitation = true;  // as the laboratory preset (decision 0015)
  s.injection.mode = engine::InjectionMode::rate;
  s.injection.rate = 1.0e-3;
  s.injection.duration = 3.0 * 3600.0;
  s.outputs.snapshot_times = {3600.0, 7200.0, 10800.0};
  return s;
}

constexpr std::array<Preset, 2> kPresets{{
    {"zhou2008-lab", "laboratory block test, 300 mm cement-sand, one pre-fracture (Zhou 2008)",
     &zhou2008_lab, "lab"},
    {"bonner-field", "tight-gas sand slice at ~3974 m, 500 m, one fault", &bonner_field, "field"},
}};

// Mass scaling stays off (1): time scaling is the cheaper lever with the
// same effect on inertia (docs/decisions/0009-time-scaling.md); its cost is
// measured in docs/fidelity.md.
constexpr std::array<Fidelity, 4> kFidelities{{
    {"draft", "~1,000 disks: pipeline checks and quick looks, outcomes not resolved", 1000, 1,
     3000, 0.1, 40},
    {"fast", "~3,000 disks", 3000, 1, 3000, 0.1, 60},
    {"standard", "~10,000 disks", 10000, 1, 3000, 0.05, 300},
    {"paper", "the preset's published resolution", 0, 1, 300, 0.05, 600},
}};

constexpr std::array<std::string_view, 5> kFidelityKeys{
    "specimen.radius_min", "numerics.mass_scaling", "numerics.time_scale",
    "numerics.damping_injection", "outputs.timeseries_interval"};

}  // namespace

std::span<const Preset> presets() { return kPresets; }

const Preset* find_preset(std::string_view name) {
  for (const auto& p : kPresets) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::span<const Fidelity> fidelities() { return kFidelities; }

const Fidelity* find_fidelity(std::string_view name) {
  for (const auto& f : kFidelities) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::span<const std::string_view> fidelity_keys() { return kFidelityKeys; }

void apply_fidelity(const Fidelity& f, engine::Scene& s, std::span<const std::string_view> given,
                    std::string_view material_family) {
  auto free = [&](std::string_view key) {
    return std::find(given.begin(), given.end(), key) == given.end();
  };
  auto material_free = std::none_of(given.begin(), given.end(), [](std::string_view k) {
    return k.substr(0, 9) == "material.";
  });
  // Resolution last-computed from the final box, porosity and r_g, so a
  // study that changes the box keeps the fidelity's particle count.
  if (f.particles > 0 && free("specimen.radius_min")) {
    s.specimen.radius_min = radius_min_for_count(s.specimen, f.particles);
  }
  if (!material_family.empty() && material_free) {
    // Nearest calibration resolution, in log distance.
    auto miss = [&](const engine::CalibratedMaterial& m) {
      return std::fabs(std::log(m.radius_min / s.specimen.radius_min));
    };
    const engine::CalibratedMaterial* best = nullptr;
    for (const engine::CalibratedMaterial& c : engine::calibrated_materials()) {
      if (c.material == material_family && (best == nullptr || miss(c) < miss(*best))) best = &c;
    }
    if (best != nullptr) s.material = best->micro;
  }
  if (free("numerics.mass_scaling")) s.numerics.mass_scaling = f.mass_scaling;
  if (free("numerics.time_scale")) s.numerics.time_scale = f.time_scale;
  if (free("numerics.damping_injection")) s.numerics.damping_injection = f.damping_injection;
  if (free("outputs.timeseries_interval")) {
    s.outputs.timeseries_interval = s.injection.duration / f.samples;
  }
}

}  // namespace fracmap::study
