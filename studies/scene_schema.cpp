#include "studies/scene_schema.h"

#include <algorithm>
#include <span>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "engine/genesis.h"
#include "engine/grading.h"

namespace fracmap::study {

namespace {

using engine::Scene;

// --- conversions between engine members and Value ---------------------------

Value to_value(double v) { return v; }
Value to_value(int v) { return static_cast<std::int64_t>(v); }
Value to_value(std::uint64_t v) { return static_cast<std::int64_t>(v); }
Value to_value(bool v) { return v; }
Value to_value(const std::vector<double>& v) { return v; }
Value to_value(engine::InjectionMode m) {
  return std::string(m == engine::InjectionMode::rate ? "rate" : "pressure");
}
Value to_value(engine::InjectionUntil u) {
  return std::string(u == engine::InjectionUntil::duration ? "duration" : "decided");
}

void assign(double& d, const Value& v) { d = std::get<double>(v); }
void assign(int& d, const Value& v) { d = static_cast<int>(std::get<std::int64_t>(v)); }
void assign(std::uint64_t& d, const Value& v) {
  d = static_cast<std::uint64_t>(std::get<std::int64_t>(v));
}
void assign(bool& d, const Value& v) { d = std::get<bool>(v); }
void assign(std::vector<double>& d, const Value& v) { d = std::get<std::vector<double>>(v); }
void assign(engine::InjectionMode& d, const Value& v) {
  d = std::get<std::string>(v) == "rate" ? engine::InjectionMode::rate
                                         : engine::InjectionMode::pressure;
}
void assign(engine::InjectionUntil& d, const Value& v) {
  d = std::get<std::string>(v) == "duration" ? engine::InjectionUntil::duration
                                             : engine::InjectionUntil::decided;
}

// Follows a chain of member pointers: member<&Scene::fluid, &Fluid::viscosity>(s).
template <auto M, auto... Ms, class T>
auto& member(T& obj) {
  if constexpr (sizeof...(Ms) == 0) {
    return obj.*M;
  } else {
    return member<Ms...>(obj.*M);
  }
}

template <auto... Ms>
Value get_scene(const Scene& s, std::size_t) {
  return to_value(member<Ms...>(s));
}
template <auto... Ms>
void set_scene(Scene& s, std::size_t, const Value& v) {
  assign(member<Ms...>(s), v);
}
template <auto M>
Value get_pf(const Scene& s, std::size_t i) {
  return to_value(s.prefractures.at(i).*M);
}
template <auto M>
void set_pf(Scene& s, std::size_t i, const Value& v) {
  assign(s.prefractures.at(i).*M, v);
}

constexpr std::array<std::string_view, 2> kInjectionModes{"rate", "pressure"};
constexpr std::array<std::string_view, 2> kInjectionUntil{"duration", "decided"};

Range closed(double lo, double hi) { return {lo, hi, false, false}; }

FieldSpec with_choices(FieldSpec f, std::span<const std::string_view> choices) {
  f.choices = choices;
  return f;
}
Range open_min(double lo, double hi) { return {lo, hi, true, false}; }

struct Row {
  std::string_view key, path;
  ValueKind kind;
  UnitKind unit;
  Range range;
  std::string_view description;
};

template <auto... Ms>
FieldSpec scene_field(Row r, bool identity = true, bool (*present)(const Scene&, std::size_t) = nullptr) {
  return FieldSpec{r.key, r.path, r.kind, r.unit, r.range, r.description, {}, identity,
                   FieldScope::scene, &get_scene<Ms...>, &set_scene<Ms...>, present};
}
template <auto M>
FieldSpec pf_field(Row r, bool (*present)(const Scene&, std::size_t) = nullptr) {
  return FieldSpec{r.key, r.path, r.kind, r.unit, r.range, r.description, {}, true,
                   FieldScope::prefracture, &get_pf<M>, &set_pf<M>, present};
}

// A graded specimen's keys: in the canonical form only when it is graded.
bool graded(const Scene& s, std::size_t) { return s.specimen.grading.graded(); }
// Decision 0035's lever, added after runs were stored: only when not 1.
bool tensile_factor_set(const Scene& s, std::size_t i) { return s.prefractures.at(i).tensile_factor != 1.0; }
// Decision 0043's smooth joint, added after runs were stored: only when on.
bool smooth_joint_set(const Scene& s, std::size_t i) { return s.prefractures.at(i).smooth_joint; }
bool joint_cohesionless_set(const Scene& s, std::size_t i) { return s.prefractures.at(i).joint_cohesionless; }
// Decision 0037's walls, added after runs were stored: only when on.
bool absorbing_set(const Scene& s, std::size_t) { return s.absorbing_walls; }

using K = ValueKind;
using U = UnitKind;
using engine::Fluid;
using engine::Injection;
using engine::Material;
using engine::Numerics;
using engine::Outputs;
using engine::PreFracture;
using engine::SpecimenSpec;

std::vector<FieldSpec> build_fields() {
  const double pi = std::numbers::pi;
  std::vector<FieldSpec> f;
  // material: micro-parameters of the bonded-particle model (PHYSICS.md 1)
  f.push_back(scene_field<&Scene::material, &Material::density>(
      {"material.density", "material.density", K::number, U::density, closed(100, 3e4),
       "grain density rho"}));
  f.push_back(scene_field<&Scene::material, &Material::contact_modulus>(
      {"material.contact_modulus", "material.contact_modulus", K::number, U::stress,
       open_min(0, 1e13), "E_c of contacts: K_n = A*E_c/L"}));
  f.push_back(scene_field<&Scene::material, &Material::stiffness_ratio>(
      {"material.stiffness_ratio", "material.stiffness_ratio", K::number, U::none,
       open_min(0, 100), "kappa = K_n/K_s of contacts"}));
  f.push_back(scene_field<&Scene::material, &Material::friction>(
      {"material.friction", "material.friction", K::number, U::none, closed(0, 10),
       "Coulomb friction coefficient of contacts"}));
  f.push_back(scene_field<&Scene::material, &Material::bond_modulus>(
      {"material.bond_modulus", "material.bond_modulus", K::number, U::stress,
       open_min(0, 1e13), "E_b of parallel bonds: kn_b = E_b/(rA+rB)"}));
  f.push_back(scene_field<&Scene::material, &Material::bond_stiffness_ratio>(
      {"material.bond_stiffness_ratio", "material.bond_stiffness_ratio", K::number, U::none,
       open_min(0, 100), "kappa_b = kn_b/ks_b of bonds"}));
  f.push_back(scene_field<&Scene::material, &Material::bond_radius_ratio>(
      {"material.bond_radius_ratio", "material.bond_radius_ratio", K::number, U::none,
       open_min(0, 2), "lambda: bond radius R = lambda*min(rA, rB)"}));
  f.push_back(scene_field<&Scene::material, &Material::bond_tensile_mean>(
      {"material.bond_tensile_mean", "material.bond_tensile_mean", K::number, U::stress,
       closed(0, 1e10), "bond tensile strength sigma_c, mean"}));
  f.push_back(scene_field<&Scene::material, &Material::bond_tensile_std>(
      {"material.bond_tensile_std", "material.bond_tensile_std", K::number, U::stress,
       closed(0, 1e10), "bond tensile strength sigma_c, standard deviation"}));
  f.push_back(scene_field<&Scene::material, &Material::bond_shear_mean>(
      {"material.bond_shear_mean", "material.bond_shear_mean", K::number, U::stress,
       closed(0, 1e10), "bond shear strength tau_c, mean"}));
  f.push_back(scene_field<&Scene::material, &Material::bond_shear_std>(
      {"material.bond_shear_std", "material.bond_shear_std", K::number, U::stress,
       closed(0, 1e10), "bond shear strength tau_c, standard deviation"}));
  // specimen: genesis inputs
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::width>(
      {"specimen.width", "specimen.width", K::number, U::length, open_min(0, 1e5),
       "box size along x"}));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::height>(
      {"specimen.height", "specimen.height", K::number, U::length, open_min(0, 1e5),
       "box size along y"}));
  f.push_back(scene_field<&Scene::thickness>(
      {"specimen.thickness", "thickness", K::number, U::length, open_min(0, 1e4),
       "out-of-plane thickness t"}));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::radius_min>(
      {"specimen.radius_min", "specimen.radius_min", K::number, U::length, open_min(0, 1e3),
       "r_min; set by the fidelity level unless given"}));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::radius_ratio>(
      {"specimen.radius_ratio", "specimen.radius_ratio", K::number, U::none, closed(1, 10),
       "r_g = r_max/r_min"}));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::porosity>(
      {"specimen.porosity", "specimen.porosity", K::number, U::none, Range{0, 0.9, true, true},
       "target 2D porosity after expansion"}));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::consolidation_strain>(
      {"specimen.consolidation_strain", "specimen.consolidation_strain", K::number, U::none,
       closed(0, 0.01), "isotropic stress installed before bonding, as a fraction of E_c"}));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::bond_gap>(
      {"specimen.bond_gap", "specimen.bond_gap", K::number, U::none, closed(0, 1),
       "bonds join pairs with gap < bond_gap*r_min"}));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::seed>(
      {"specimen.seed", "specimen.seed", K::integer, U::none,
       closed(0, static_cast<double>(std::numeric_limits<std::int64_t>::max())),
       "genesis seed; [study] seeds sets it per run"}));
  // specimen: grading (docs/decisions/0036)
  using engine::Grading;
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::grading, &Grading::ratio>(
      {"specimen.grading", "specimen.grading", K::number, U::none, closed(1, 4),
       "graded specimen: R = r_min far from the fine region over r_min in it; 1 = uniform (at most 4: genesis draws a spot by rejection at 1/R^2)"},
      true, &graded));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::grading, &Grading::transition>(
      {"specimen.grading_transition", "specimen.grading_transition", K::number, U::length,
       open_min(0, 1e5), "distance from the fine region over which r_min grows smoothly to R*r_min"},
      true, &graded));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::grading, &Grading::margin>(
      {"specimen.grading_margin", "specimen.grading_margin", K::number, U::none, closed(0, 1e3),
       "default fine region: borehole, pre-fractures and the path between, widened by this times the largest L_h"},
      true, &graded));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::grading, &Grading::box_x>(
      {"specimen.grading_box_x", "specimen.grading_box_x", K::number_array, U::length,
       closed(-1e5, 1e5), "fine region as a rectangle instead: [min, max] along x from the box centre (with grading_box_y)"},
      true, &graded));
  f.push_back(scene_field<&Scene::specimen, &SpecimenSpec::grading, &Grading::box_y>(
      {"specimen.grading_box_y", "specimen.grading_box_y", K::number_array, U::length,
       closed(-1e5, 1e5), "fine region as a rectangle: [min, max] along y from the box centre (with grading_box_x)"},
      true, &graded));
  // confinement
  f.push_back(scene_field<&Scene::sigma_H>(
      {"confinement.sigma_H", "sigma_H", K::number, U::stress, closed(0, 1e10),
       "effective stress on the walls normal to x"}));
  f.push_back(scene_field<&Scene::sigma_h>(
      {"confinement.sigma_h", "sigma_h", K::number, U::stress, closed(0, 1e10),
       "effective stress on the walls normal to y"}));
  f.push_back(scene_field<&Scene::absorbing_walls>(
      {"confinement.absorbing_walls", "absorbing_walls", K::boolean, U::none, closed(0, 0),
       "the walls absorb the waves that reach them (viscous dashpots) from the injection's start; false: they reflect"},
      true, &absorbing_set));
  // borehole
  f.push_back(scene_field<&Scene::borehole_radius>(
      {"borehole.radius", "borehole_radius", K::number, U::length, closed(0, 1e3),
       "r_bh at the centre; 0 = no borehole"}));
  // prefracture (array of tables)
  f.push_back(pf_field<&PreFracture::theta>(
      {"prefracture.theta", "theta", K::number, U::angle, closed(0, pi),
       "angle to the x axis (sigma_H direction)"}));
  f.push_back(pf_field<&PreFracture::distance>(
      {"prefracture.distance", "distance", K::number, U::length, closed(0, 1e5),
       "L_d: centre along +x from the borehole"}));
  f.push_back(pf_field<&PreFracture::half_length>(
      {"prefracture.half_length", "half_length", K::number, U::length, open_min(0, 1e5),
       "L_h: half-length"}));
  f.push_back(pf_field<&PreFracture::thickness>(
      {"prefracture.thickness", "thickness", K::number, U::length, open_min(0, 1e4),
       "L_t: band thickness"}));
  f.push_back(pf_field<&PreFracture::strength_ratio>(
      {"prefracture.strength_ratio", "strength_ratio", K::number, U::none, closed(0, 10),
       "alpha: bond strengths in the band times alpha"}));
  f.push_back(pf_field<&PreFracture::tensile_factor>(
      {"prefracture.tensile_factor", "tensile_factor", K::number, U::none, open_min(0, 100),
       "band bonds' tensile strength times alpha times this (1: both strengths times alpha, "
       "the reference's; a diagnostic lever, decision 0035)"},
      &tensile_factor_set));
  f.push_back(pf_field<&PreFracture::aperture_ratio>(
      {"prefracture.aperture_ratio", "aperture_ratio", K::number, U::none, open_min(0, 1e3),
       "beta: residual aperture in the band times beta"}));
  f.push_back(pf_field<&PreFracture::smooth_joint>(
      {"prefracture.smooth_joint", "smooth_joint", K::boolean, U::none, closed(0, 0),
       "the band's centre line is a smooth joint: pairs straddling it are loaded along its "
       "normal and slide along it (decision 0043; off: the reference's band of weakened bonds)"},
      &smooth_joint_set));
  f.push_back(pf_field<&PreFracture::joint_cohesionless>(
      {"prefracture.joint_cohesionless", "joint_cohesionless", K::boolean, U::none, closed(0, 0),
       "with smooth_joint: the joint's own pairs start unbonded, a cohesionless interface with "
       "the contacts' friction (decision 0043)"},
      &joint_cohesionless_set));
  // fluid
  f.push_back(scene_field<&Scene::fluid, &Fluid::viscosity>(
      {"fluid.viscosity", "fluid.viscosity", K::number, U::viscosity, open_min(0, 1e6),
       "dynamic viscosity mu"}));
  f.push_back(scene_field<&Scene::fluid, &Fluid::bulk_modulus>(
      {"fluid.bulk_modulus", "fluid.bulk_modulus", K::number, U::stress, open_min(0, 1e12),
       "fluid bulk modulus K_f"}));
  f.push_back(scene_field<&Scene::fluid, &Fluid::permeability>(
      {"fluid.permeability", "fluid.permeability", K::number, U::permeability, open_min(0, 1),
       "target intact permeability k"}));
  f.push_back(scene_field<&Scene::fluid, &Fluid::aperture_force>(
      {"fluid.aperture_force", "fluid.aperture_force", K::number, U::force, closed(0, 1e12),
       "F0 of w = w0*F0/(F+F0); 0 = mean normal force F of the pressed pairs at start"}));
  f.push_back(scene_field<&Scene::fluid, &Fluid::drained_boundary>(
      {"fluid.drained_boundary", "fluid.drained_boundary", K::boolean, U::none, closed(0, 0),
       "outer boundary drained (P = 0) instead of sealed"}));
  f.push_back(scene_field<&Scene::fluid, &Fluid::cavitation>(
      {"fluid.cavitation", "fluid.cavitation", K::boolean, U::none, closed(0, 0),
       "pore pressure clamped at 0 (the fluid cavitates; the presets set it); false keeps suction"}));
  // injection
  f.push_back(scene_field<&Scene::inject>(
      {"injection.enabled", "inject", K::boolean, U::none, closed(0, 0),
       "false: no injection and no fluid network"}));
  f.push_back(with_choices(scene_field<&Scene::injection, &Injection::mode>(
                               {"injection.mode", "injection.mode", K::enumeration, U::none, closed(0, 0),
                                "rate (constant q_i) or pressure (constant borehole pressure)"}),
                           kInjectionModes));
  f.push_back(scene_field<&Scene::injection, &Injection::rate>(
      {"injection.rate", "injection.rate", K::number, U::flow_rate, closed(0, 1e3),
       "q_i, per metre of thickness"}));
  f.push_back(scene_field<&Scene::injection, &Injection::pressure>(
      {"injection.pressure", "injection.pressure", K::number, U::stress, closed(0, 1e10),
       "borehole pressure in pressure mode"}));
  f.push_back(scene_field<&Scene::injection, &Injection::duration>(
      {"injection.duration", "injection.duration", K::number, U::time, open_min(0, 1e9),
       "injected time (run length; the cap when until = \"decided\")"}));
  f.push_back(with_choices(
      scene_field<&Scene::injection, &Injection::until>(
          {"injection.until", "injection.until", K::enumeration, U::none, closed(0, 0),
           "duration (inject for duration_s) or decided (stop once every pre-fracture's class has its evidence)"}),
      kInjectionUntil));
  // numerics
  f.push_back(scene_field<&Scene::numerics, &Numerics::timestep_safety>(
      {"numerics.timestep_safety", "numerics.timestep_safety", K::number, U::none,
       open_min(0, 1), "dt = safety * critical step"}));
  f.push_back(scene_field<&Scene::numerics, &Numerics::fixed_timestep>(
      {"numerics.fixed_timestep", "numerics.fixed_timestep", K::number, U::time, closed(0, 1),
       ">0 forces dt (health checks still apply)"}));
  f.push_back(scene_field<&Scene::numerics, &Numerics::mass_scaling>(
      {"numerics.mass_scaling", "numerics.mass_scaling", K::number, U::none, closed(1, 1e12),
       "factor s >= 1 on particle mass and inertia"}));
  f.push_back(scene_field<&Scene::numerics, &Numerics::time_scale>(
      {"numerics.time_scale", "numerics.time_scale", K::number, U::none, closed(1, 1e6),
       "injection s times faster at viscosity / s (same fluid problem, less inertia-free)"}));
  f.push_back(scene_field<&Scene::numerics, &Numerics::damping_preparation>(
      {"numerics.damping_preparation", "numerics.damping_preparation", K::number, U::none,
       closed(0, 1), "local damping while equilibrating"}));
  f.push_back(scene_field<&Scene::numerics, &Numerics::damping_injection>(
      {"numerics.damping_injection", "numerics.damping_injection", K::number, U::none,
       closed(0, 1), "local damping during injection"}));
  f.push_back(scene_field<&Scene::numerics, &Numerics::threads>(
      {"numerics.threads", "numerics.threads", K::integer, U::none, closed(1, 1024),
       "intra-run threads; not part of the run id (results do not depend on it)"},
      false));
  // outputs
  f.push_back(scene_field<&Scene::outputs, &Outputs::snapshot_times>(
      {"outputs.snapshot_times", "outputs.snapshot_times", K::number_array, U::time,
       closed(0, 1e9), "injected times of field snapshots, increasing"}));
  f.push_back(scene_field<&Scene::outputs, &Outputs::timeseries_interval>(
      {"outputs.timeseries_interval", "outputs.timeseries_interval", K::number, U::time,
       open_min(0, 1e9), "cadence of the time series"}));
  f.push_back(scene_field<&Scene::outputs, &Outputs::seismicity>(
      {"outputs.seismicity", "outputs.seismicity", K::boolean, U::none, closed(0, 0),
       "cluster cracks into seismic events"}));
  f.push_back(scene_field<&Scene::outputs, &Outputs::energy>(
      {"outputs.energy", "outputs.energy", K::boolean, U::none, closed(0, 0),
       "full energy bookkeeping"}));
  // analysis: seismic events and interaction classes (engine/analysis.h)
  using engine::Analysis;
  using engine::ClassifyThresholds;
  using engine::SeismicSettings;
  f.push_back(scene_field<&Scene::analysis, &Analysis::seismic, &SeismicSettings::cluster_diameters>(
      {"analysis.cluster_diameters", "analysis.cluster_diameters", K::number, U::none,
       open_min(0, 1e6), "a crack joins an event within this many mean grain diameters of its cracks"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::seismic, &SeismicSettings::shear_wave_speed>(
      {"analysis.shear_wave_speed", "analysis.shear_wave_speed", K::number, U::velocity,
       closed(0, 1e5), "duration rule: an event stays active for its extent / this speed; 0 estimates it from the packing"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::seismic, &SeismicSettings::type_threshold>(
      {"analysis.type_threshold", "analysis.type_threshold", K::number, U::none,
       closed(0, 1), "source type: explosive above it, implosive below minus it, shear between"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::link_diameters>(
      {"analysis.link_diameters", "analysis.link_diameters", K::number, U::none,
       open_min(0, 1e6), "cracks closer than this many grain diameters form one path"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::cross_diameters>(
      {"analysis.cross_diameters", "analysis.cross_diameters", K::number, U::none,
       closed(0, 1e6), "crossing reach beyond the band: at least this many grain diameters"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::cross_fraction>(
      {"analysis.cross_fraction", "analysis.cross_fraction", K::number, U::none,
       closed(0, 1e3), "crossing reach beyond the band: at least this fraction of L_h"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::cross_min_cracks>(
      {"analysis.cross_min_cracks", "analysis.cross_min_cracks", K::integer, U::none,
       closed(1, 1e9), "fewest cracks a crossing path holds beyond the band"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify,
                          &ClassifyThresholds::strand_separation_diameters>(
      {"analysis.strand_separation_diameters", "analysis.strand_separation_diameters",
       K::number, U::none, closed(0, 1e6), "crossing roots farther apart (grain diameters) are strands"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::offset_diameters>(
      {"analysis.offset_diameters", "analysis.offset_diameters", K::number, U::none,
       closed(0, 1e6), "offset crossing: re-initiation at least this many grain diameters along"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::offset_fraction>(
      {"analysis.offset_fraction", "analysis.offset_fraction", K::number, U::none,
       closed(0, 1e3), "offset crossing: and at least this fraction of L_h"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::dilate_front_diameters>(
      {"analysis.dilate_front_diameters", "analysis.dilate_front_diameters", K::number, U::none,
       closed(0, 1e6), "dilation: pressure above sigma_n spreads along the band at least this many grain diameters"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::dilate_front_fraction>(
      {"analysis.dilate_front_fraction", "analysis.dilate_front_fraction", K::number, U::none,
       closed(0, 2), "dilation: and at least this fraction of L_h from the intersection"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::arrest_volume_ratio>(
      {"analysis.arrest_volume_ratio", "analysis.arrest_volume_ratio", K::number, U::none,
       closed(0, 1e3), "arrest: injection after arrival, in units of the volume injected up to arrival"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::arrest_min_shear>(
      {"analysis.arrest_min_shear", "analysis.arrest_min_shear", K::integer, U::none,
       closed(0, 1e9), "arrest: fewest band shear cracks since arrival (slip)"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::arrest_pressure_ratio>(
      {"analysis.arrest_pressure_ratio", "analysis.arrest_pressure_ratio", K::number, U::none,
       closed(0, 1e3), "arrest: band pressure away from the intersection stays at most this times sigma_n"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::dilate_min_tensile>(
      {"analysis.dilate_min_tensile", "analysis.dilate_min_tensile", K::integer, U::none,
       closed(0, 1e9), "dilation: fewest tensile cracks in the band"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify, &ClassifyThresholds::bin_diameters>(
      {"analysis.bin_diameters", "analysis.bin_diameters", K::number, U::none,
       open_min(0, 1e6), "length bins of the band trace, in grain diameters"}));
  f.push_back(scene_field<&Scene::analysis, &Analysis::classify,
                          &ClassifyThresholds::band_margin_diameters>(
      {"analysis.band_margin_diameters", "analysis.band_margin_diameters", K::number,
       U::none, closed(0, 1e6), "pressure samples within L_t/2 + this many grain diameters are in the band"}));
  std::sort(f.begin(), f.end(),
            [](const FieldSpec& a, const FieldSpec& b) { return a.key < b.key; });
  return f;
}

constexpr std::array<std::string_view, 10> kSections{
    "material", "specimen", "confinement", "borehole", "prefracture",
    "fluid",    "injection", "numerics",   "outputs",  "analysis"};

constexpr std::array<Alias, 22> kAliases{{
    {"theta", "prefracture.theta"},
    {"alpha", "prefracture.strength_ratio"},
    {"beta", "prefracture.aperture_ratio"},
    {"L_d", "prefracture.distance"},
    {"L_h", "prefracture.half_length"},
    {"L_t", "prefracture.thickness"},
    {"sigma_H", "confinement.sigma_H"},
    {"sigma_h", "confinement.sigma_h"},
    {"seed", "specimen.seed"},
    {"radius_min", "specimen.radius_min"},
    {"r_g", "specimen.radius_ratio"},
    {"porosity", "specimen.porosity"},
    {"r_bh", "borehole.radius"},
    {"viscosity", "fluid.viscosity"},
    {"K_f", "fluid.bulk_modulus"},
    {"permeability", "fluid.permeability"},
    {"q_i", "injection.rate"},
    {"duration", "injection.duration"},
    {"mass_scaling", "numerics.mass_scaling"},
    {"time_scale", "numerics.time_scale"},
    {"damping", "numerics.damping_injection"},
    {"threads", "numerics.threads"},
}};

std::string format_bound(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  bool lo = min_open ? v > min : v >= min;
  bool hi = max_open ? v < max : v <= max;
  return lo && hi;
}

std::string Range::describe(UnitKind unit) const {
  std::string s = fmt::format("{}{}, {}{}", min_open ? "(" : "[", format_bound(min),
                              format_bound(max), max_open ? ")" : "]");
  if (unit != UnitKind::none) s += fmt::format(" {}", si_unit_name(unit));
  return s;
}

std::string_view FieldSpec::section() const { return key.substr(0, key.find('.')); }
std::string_view FieldSpec::name() const { return key.substr(key.find('.') + 1); }

std::span<const FieldSpec> scene_fields() {
  static const std::vector<FieldSpec> fields = build_fields();
  return fields;
}

const FieldSpec* find_field(std::string_view key) {
  auto fields = scene_fields();
  auto it = std::lower_bound(fields.begin(), fields.end(), key,
                             [](const FieldSpec& f, std::string_view k) { return f.key < k; });
  return it != fields.end() && it->key == key ? &*it : nullptr;
}

std::span<const std::string_view> sections() { return kSections; }
std::span<const Alias> aliases() { return kAliases; }

std::string FieldRef::path() const {
  if (field == nullptr) return "";
  if (field->scope == FieldScope::prefracture) {
    return fmt::format("prefracture[{}].{}", index.value_or(0), field->name());
  }
  return std::string(field->key);
}

bool FieldRef::operator==(const FieldRef& o) const {
  return field == o.field && index.value_or(0) == o.index.value_or(0);
}

std::string_view value_kind_name(ValueKind kind) {
  switch (kind) {
    case ValueKind::number: return "a number";
    case ValueKind::integer: return "an integer";
    case ValueKind::boolean: return "a boolean";
    case ValueKind::string: return "a string";
    case ValueKind::enumeration: return "a string";
    case ValueKind::number_array: return "an array of numbers";
  }
  return "?";
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + cost});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string suggest(std::string_view word, std::span<const std::string> candidates) {
  auto lower = [](std::string_view s) {
    std::string r(s);
    for (char& c : r) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return r;
  };
  const std::string lw = lower(word);
  std::string best;
  std::size_t best_d = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::string lc = lower(c);
    // A case-only difference is the most likely typo; then edit distance.
    const std::size_t d = lc == lw ? 0 : edit_distance(word, c);
    // Accept up to 2 edits, a third of a long word, or a prefix (fastest -> fast).
    const bool near = d <= 2 || d * 3 <= word.size() ||
                      (!c.empty() && (word.starts_with(c) || std::string_view(c).starts_with(word)));
    if (near && d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

double estimated_particle_count(const engine::SpecimenSpec& spec) {
  const double rg = spec.radius_ratio;
  const double mean_r2 = spec.radius_min * spec.radius_min * (1.0 + rg + rg * rg) / 3.0;
  return (1.0 - spec.porosity) * spec.width * spec.height / (std::numbers::pi * mean_r2);
}

double estimated_particle_count(const engine::Scene& scene) {
  if (!scene.specimen.grading.graded() || !engine::grading_problem(scene).empty()) {
    return estimated_particle_count(scene.specimen);
  }
  return static_cast<double>(engine::expected_particle_count(engine::genesis_spec(scene)));
}

double radius_min_for_count(const engine::SpecimenSpec& spec, double particles) {
  const double rg = spec.radius_ratio;
  const double solid = (1.0 - spec.porosity) * spec.width * spec.height;
  return std::sqrt(3.0 * solid / (std::numbers::pi * particles * (1.0 + rg + rg * rg)));
}

}  // namespace fracmap::study
