// `fracmap labtest` and `fracmap calibrate`: virtual lab tests on a fresh
// specimen of a shipped calibrated material (strength and permeability),
// and the calibration search.
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.h"
#include "engine/calibrate.h"
#include "engine/labtest.h"
#include "engine/materials.h"
#include "studies/presets.h"

namespace fracmap::cli {

namespace {

struct LabArgs {
  std::string material = "lab";
  std::string fidelity = "fast";
  std::string test = "all";
  double width = 0.0;   // m, 0: the calibration specimen
  double height = 0.0;  // m
  double notch = 0.2;    // notch half-length over specimen width (toughness test)
  double lateral = 0.0;  // MPa, lateral confinement of the tension tests
  double sigma_x = -1.0;        // MPa, permeability test; < 0: the material's preset
  double sigma_y = -1.0;        // MPa
  double permeability_md = 0.0; // mD, target of w0; 0: the material's preset
  std::uint64_t seed = 1;
  int threads = 1;
  bool json = false;
  std::string curve;     // CSV path for the compression curve, empty: none
};

const engine::CalibratedMaterial& lookup(const LabArgs& a) {
  const engine::CalibratedMaterial* c = engine::find_calibrated(a.material, a.fidelity);
  if (!c) {
    std::string known;
    for (const auto& s : engine::calibrated_materials()) {
      known += fmt::format("{}{}/{}", known.empty() ? "" : ", ", s.material, s.fidelity);
    }
    throw UsageError(fmt::format("no calibrated set for material '{}' at fidelity '{}' (known: {})",
                                 a.material, a.fidelity, known));
  }
  return *c;
}

engine::SpecimenSpec lab_spec(const engine::CalibratedMaterial& c, const LabArgs& a) {
  engine::SpecimenSpec s;
  s.width = a.width > 0.0 ? a.width : c.lab_width;
  s.height = a.height > 0.0 ? a.height : c.lab_height;
  s.radius_min = c.radius_min;
  s.radius_ratio = c.radius_ratio;
  s.seed = a.seed;
  return s;
}

// The stress-strain curve of the compression test to failure, as CSV.
void write_curve(const std::string& path, const engine::UniaxialResult& u) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  fmt::print(f, "axial_strain,lateral_strain,axial_stress_Pa\n");
  for (const engine::CurvePoint& c : u.curve) {
    fmt::print(f, "{},{},{}\n", c.axial_strain, c.lateral_strain, c.axial_stress);
  }
  if (std::fclose(f) != 0) throw std::runtime_error("cannot write " + path);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A fresh specimen of the material for the tests; genesis_s: its wall time.
engine::Specimen fresh_specimen(const engine::CalibratedMaterial& c, const LabArgs& a,
                                double& genesis_s) {
  auto t0 = std::chrono::steady_clock::now();
  engine::GenesisOptions g;
  g.threads = a.threads;
  engine::Specimen s = engine::make_specimen(c.micro, lab_spec(c, a), g);
  genesis_s = seconds_since(t0);
  return s;
}

void add_common(CLI::App* sub, LabArgs& a) {
  sub->add_option("--material", a.material, "Material: lab (Zhou 2008 cement-sand) or field")
      ->capture_default_str();
  sub->add_option("--fidelity", a.fidelity, "Fidelity level: fast, standard or paper")
      ->capture_default_str();
  sub->add_option("--width", a.width, "Specimen width in m (default: the calibration specimen)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--height", a.height, "Specimen height in m")->check(CLI::PositiveNumber);
  sub->add_option("-t,--threads", a.threads, "Threads per run")->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_flag("--json", a.json, "Print one JSON object instead of a table");
}

constexpr double kMilliDarcy = 9.869233e-16;  // m^2

// The shipped scene of the material (its fluid, stresses and permeability).
engine::Scene material_scene(const LabArgs& a) {
  for (const study::Preset& p : study::presets()) {
    if (p.material == a.material) return p.make();
  }
  return engine::Scene{};
}

int run_permeability(const LabArgs& a) {
  const engine::CalibratedMaterial& c = lookup(a);
  const engine::Scene scene = material_scene(a);
  double genesis_s = 0.0;
  engine::Specimen s = fresh_specimen(c, a, genesis_s);
  engine::PermeabilityOptions o;
  o.threads = a.threads;
  o.sigma_x = a.sigma_x >= 0.0 ? a.sigma_x * 1e6 : scene.sigma_H;
  o.sigma_y = a.sigma_y >= 0.0 ? a.sigma_y * 1e6 : scene.sigma_h;
  o.permeability = a.permeability_md > 0.0 ? a.permeability_md * kMilliDarcy : scene.fluid.permeability;
  o.viscosity = scene.fluid.viscosity;
  o.bulk_modulus = scene.fluid.bulk_modulus;
  o.aperture_force = scene.fluid.aperture_force;
  auto t1 = std::chrono::steady_clock::now();
  engine::PermeabilityResult r = engine::permeability_test(s, o);
  double tests_s = seconds_since(t1);
  bool ok = r.status == engine::RunStatus::ok;
  const engine::PermeabilityState& u = r.unloaded;
  const engine::PermeabilityState& l = r.loaded;
  const engine::PermeabilityState& k = r.carried;
  if (a.json) {
    fmt::print("{{\"material\":\"{}\",\"fidelity\":\"{}\",\"particles\":{},\"bonds\":{},"
               "\"porosity\":{},\"width_m\":{},\"height_m\":{},\"seed\":{},"
               "\"sigma_x_Pa\":{},\"sigma_y_Pa\":{},\"wall_stress_x_Pa\":{},\"wall_stress_y_Pa\":{},"
               "\"viscosity_Pa_s\":{},\"bulk_modulus_Pa\":{},"
               "\"target_permeability_m2\":{},\"target_permeability_md\":{},",
               a.material, a.fidelity, s.particle_count(), s.bond_a.size(), s.porosity,
               lab_spec(c, a).width, lab_spec(c, a).height, a.seed, o.sigma_x, o.sigma_y,
               l.stress_x, l.stress_y, o.viscosity, o.bulk_modulus, o.permeability,
               o.permeability / kMilliDarcy);
    fmt::print("\"permeability_formula_m2\":{},\"permeability_formula_md\":{},"
               "\"permeability_specified_m2\":{},\"permeability_m2\":{},\"permeability_md\":{},"
               "\"permeability_x_m2\":{},\"permeability_y_m2\":{},"
               "\"network_permeability_x_m2\":{},\"network_permeability_y_m2\":{},"
               "\"residual_aperture_m\":{},\"aperture_force_N\":{},\"pipes\":{},",
               l.formula, l.formula / kMilliDarcy, l.specified, l.darcy(), l.darcy() / kMilliDarcy,
               l.darcy_x, l.darcy_y, l.network_x, l.network_y, l.residual_aperture,
               l.aperture_force, l.pipes);
    fmt::print("\"unloaded_permeability_formula_m2\":{},\"unloaded_permeability_formula_md\":{},"
               "\"unloaded_permeability_specified_m2\":{},\"unloaded_permeability_m2\":{},"
               "\"unloaded_permeability_md\":{},\"unloaded_permeability_x_m2\":{},"
               "\"unloaded_permeability_y_m2\":{},\"unloaded_wall_stress_x_Pa\":{},"
               "\"unloaded_wall_stress_y_Pa\":{},\"unloaded_residual_aperture_m\":{},"
               "\"unloaded_aperture_force_N\":{},\"unloaded_pipes\":{},",
               u.formula, u.formula / kMilliDarcy, u.specified, u.darcy(), u.darcy() / kMilliDarcy,
               u.darcy_x, u.darcy_y, u.stress_x, u.stress_y, u.residual_aperture, u.aperture_force,
               u.pipes);
    fmt::print("\"carried_permeability_formula_m2\":{},\"carried_permeability_m2\":{},"
               "\"steps\":{},\"genesis_s\":{:.3f},\"tests_s\":{:.3f},"
               "\"status\":\"{}\"}}\n",
               k.formula, k.darcy(), r.steps, genesis_s, tests_s, ok ? "ok" : "failed");
  } else {
    fmt::print("material {} at fidelity {}: {} particles, {} bonds, porosity {:.3f}\n",
               a.material, a.fidelity, s.particle_count(), s.bond_a.size(), s.porosity);
    fmt::print("fluid mu {} Pa s, K_f {:.3g} GPa; target k {:.4g} mD sets w0\n", o.viscosity,
               o.bulk_modulus / 1e9, o.permeability / kMilliDarcy);
    fmt::print("{:<34} {:>10} {:>10} {:>10} {:>10} {:>10}\n", "permeability (mD)", "specified",
               "formula", "Darcy", "Darcy x", "Darcy y");
    auto row = [](const std::string& name, const engine::PermeabilityState& st) {
      fmt::print("{:<34} {:>10.4g} {:>10.4g} {:>10.4g} {:>10.4g} {:>10.4g}\n", name,
                 st.specified / kMilliDarcy, st.formula / kMilliDarcy, st.darcy() / kMilliDarcy,
                 st.darcy_x / kMilliDarcy, st.darcy_y / kMilliDarcy);
    };
    row(fmt::format("unloaded ({:.2f}, {:.2f} MPa)", u.stress_x / 1e6, u.stress_y / 1e6), u);
    row(fmt::format("loaded ({:.2f}, {:.2f} MPa)", l.stress_x / 1e6, l.stress_y / 1e6), l);
    row("unloaded network, loaded", k);
    fmt::print("w0 {:.4g} um, F0 {:.4g} N (loaded build); w0 {:.4g} um, F0 {:.4g} N (unloaded)\n",
               l.residual_aperture * 1e6, l.aperture_force, u.residual_aperture * 1e6,
               u.aperture_force);
    fmt::print("genesis {:.1f} s, test {:.1f} s ({} mechanical steps), status {}\n", genesis_s,
               tests_s, r.steps, ok ? "ok" : "failed");
  }
  return ok ? kExitOk : kExitRuntime;
}

int run_labtest(const LabArgs& a) {
  if (a.test == "permeability") return run_permeability(a);
  const engine::CalibratedMaterial& c = lookup(a);
  double genesis_s = 0.0;
  engine::Specimen s = fresh_specimen(c, a, genesis_s);
  engine::LabOptions o;
  o.threads = a.threads;
  engine::LabOptions tension_options = o;
  tension_options.lateral_stress = a.lateral * 1e6;
  bool ucs = a.test == "all" || a.test == "ucs";
  bool tension = a.test == "all" || a.test == "tension";
  bool toughness = a.test == "all" || a.test == "toughness";
  engine::UniaxialResult u;
  engine::UniaxialResult e;
  engine::TensileResult t, k;
  auto t1 = std::chrono::steady_clock::now();
  if (ucs) {
    engine::LabOptions elastic = o;
    elastic.elastic_strain = engine::kElasticStrain;
    e = engine::uniaxial_test(s, elastic);
    u = engine::uniaxial_test(s, o);
    if (!a.curve.empty()) write_curve(a.curve, u);
  }
  if (tension) t = engine::direct_tension_test(s, tension_options);
  if (toughness) {
    engine::LabOptions notched = tension_options;
    notched.notch_half_length = a.notch * lab_spec(c, a).width;
    k = engine::direct_tension_test(s, notched);
  }
  double tests_s = seconds_since(t1);
  bool ok = u.status == engine::RunStatus::ok && t.status == engine::RunStatus::ok &&
            e.status == engine::RunStatus::ok && k.status == engine::RunStatus::ok;
  if (a.json) {
    fmt::print("{{\"material\":\"{}\",\"fidelity\":\"{}\",\"particles\":{},\"bonds\":{},"
               "\"porosity\":{},\"width_m\":{},\"height_m\":{},\"seed\":{}",
               a.material, a.fidelity, s.particle_count(), s.bond_a.size(), s.porosity,
               lab_spec(c, a).width, lab_spec(c, a).height, a.seed);
    if (ucs) {
      fmt::print(",\"youngs_modulus_Pa\":{},\"poisson_ratio\":{},\"ucs_Pa\":{},"
                 "\"ucs_peak_strain\":{},\"ucs_cracks_tensile\":{},\"ucs_cracks_shear\":{}",
                 e.youngs_modulus, e.poisson_ratio, u.ucs, u.peak_strain, u.cracks_tensile,
                 u.cracks_shear);
    }
    if (tension) {
      fmt::print(",\"tensile_strength_Pa\":{},\"tension_cracks_tensile\":{},"
                 "\"tension_cracks_shear\":{}",
                 t.tensile_strength, t.cracks_tensile, t.cracks_shear);
    }
    if (toughness) {
      fmt::print(",\"fracture_toughness_Pa_m05\":{},\"notch_half_length_m\":{},"
                 "\"notched_peak_stress_Pa\":{}",
                 k.fracture_toughness, k.notch_half_length, k.tensile_strength);
    }
    fmt::print(",\"targets\":{{\"youngs_modulus_Pa\":{},\"poisson_ratio\":{},"
               "\"tensile_strength_Pa\":{},\"ucs_Pa\":{}}},\"genesis_s\":{:.3f},"
               "\"tests_s\":{:.3f},\"status\":\"{}\"}}\n",
               c.target_E, c.target_nu, c.target_T, c.target_ucs, genesis_s, tests_s,
               ok ? "ok" : "failed");
  } else {
    fmt::print("material {} at fidelity {}: {} particles, {} bonds, porosity {:.3f}\n",
               a.material, a.fidelity, s.particle_count(), s.bond_a.size(), s.porosity);
    fmt::print("{:<22} {:>12} {:>12}\n", "property", "measured", "target");
    if (ucs) {
      fmt::print("{:<22} {:>12.3f} {:>12.3f}\n", "E (GPa)", e.youngs_modulus / 1e9, c.target_E / 1e9);
      fmt::print("{:<22} {:>12.3f} {:>12.3f}\n", "nu", e.poisson_ratio, c.target_nu);
      fmt::print("{:<22} {:>12.2f} {:>12}\n", "UCS (MPa)", u.ucs / 1e6,
                 c.target_ucs > 0.0 ? fmt::format("{:.2f}", c.target_ucs / 1e6) : "-");
      fmt::print("{:<22} {:>12} {:>12}\n", "UCS cracks (t/s)",
                 fmt::format("{}/{}", u.cracks_tensile, u.cracks_shear), "-");
    }
    if (tension) {
      fmt::print("{:<22} {:>12.3f} {:>12.3f}\n", "tensile (MPa)", t.tensile_strength / 1e6,
                 c.target_T / 1e6);
    }
    if (toughness) {
      fmt::print("{:<22} {:>12.3f} {:>12}\n", "K_IC (MPa m^1/2)", k.fracture_toughness / 1e6, "-");
      fmt::print("{:<22} {:>12.1f} {:>12}\n", "  notch a (mm)", k.notch_half_length * 1e3, "-");
    }
    fmt::print("genesis {:.1f} s, tests {:.1f} s, status {}\n", genesis_s, tests_s,
               ok ? "ok" : "failed");
  }
  return ok ? kExitOk : kExitRuntime;
}

struct CalArgs : LabArgs {
  double target_e = 0.0, target_nu = -1.0, target_t = 0.0;
  double target_ucs = -1.0;   // MPa, < 0: the set's (0: no UCS target)
  double shear_ratio = 0.0;   // -, start tau_c/sigma_c; 0: the set's
  int iterations = 8;
  std::vector<std::uint64_t> seeds{1, 2, 3};
};

// "a b c" of a per-seed column, in the given unit.
std::string seed_list(const std::vector<double>& v, double unit, int digits) {
  std::string out;
  for (double x : v) out += fmt::format("{}{:.{}f}", out.empty() ? "" : " ", x / unit, digits);
  return out;
}

int run_calibrate(const CalArgs& a) {
  const engine::CalibratedMaterial& c = lookup(a);
  engine::CalibrationTargets targets{a.target_e > 0 ? a.target_e * 1e9 : c.target_E,
                                     a.target_nu >= 0 ? a.target_nu : c.target_nu,
                                     a.target_t > 0 ? a.target_t * 1e6 : c.target_T,
                                     a.target_ucs >= 0 ? a.target_ucs * 1e6 : c.target_ucs};
  engine::Material start = c.micro;
  if (a.shear_ratio > 0.0) {  // the tensile strengths' std/mean for shear too
    start.bond_shear_mean = a.shear_ratio * start.bond_tensile_mean;
    start.bond_shear_std = a.shear_ratio * start.bond_tensile_std;
  }
  engine::CalibrationOptions o;
  o.specimen = lab_spec(c, a);
  o.seeds = a.seeds;
  o.lab.threads = a.threads;
  o.max_iterations = a.iterations;
  auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](const engine::CalibrationStep& s) {
    if (a.json) return;
    fmt::print("E_c {:.5g} Pa  kappa {:.4f}  sigma_c {:.5g} Pa  tau_c/sigma_c {:.4f}  ->  E {:.4g} GPa"
               "  nu {:.4f}  T {:.4g} MPa{}  ({:.0f} s)\n",
               s.material.contact_modulus, s.material.stiffness_ratio,
               s.material.bond_tensile_mean, s.shear_ratio(), s.youngs_modulus / 1e9,
               s.poisson_ratio, s.tensile_strength / 1e6,
               s.seed_ucs.empty() ? "" : fmt::format("  UCS {:.4g} MPa", s.ucs / 1e6),
               seconds_since(t0));
    std::fflush(stdout);
  };
  engine::CalibrationResult r = engine::calibrate(start, targets, o, progress);
  const engine::Material& m = r.material;
  if (a.json) {
    fmt::print("{{\"converged\":{},\"ucs_limited\":{},\"iterations\":{},\"contact_modulus_Pa\":{},"
               "\"bond_modulus_Pa\":{},\"stiffness_ratio\":{},\"bond_stiffness_ratio\":{},"
               "\"bond_tensile_mean_Pa\":{},\"bond_tensile_std_Pa\":{},\"bond_shear_mean_Pa\":{},"
               "\"bond_shear_std_Pa\":{},\"shear_ratio\":{},\"youngs_modulus_Pa\":{},"
               "\"poisson_ratio\":{},\"tensile_strength_Pa\":{},\"ucs_Pa\":{},"
               "\"target_ucs_Pa\":{},\"seeds\":[{}],"
               "\"seed_youngs_modulus_Pa\":[{}],\"seed_poisson_ratio\":[{}],"
               "\"seed_tensile_strength_Pa\":[{}],\"seed_ucs_Pa\":[{}],\"wall_s\":{:.2f}}}\n",
               r.converged, r.ucs_limited, r.history.size(), m.contact_modulus, m.bond_modulus,
               m.stiffness_ratio, m.bond_stiffness_ratio, m.bond_tensile_mean,
               m.bond_tensile_std, m.bond_shear_mean, m.bond_shear_std, r.final_step.shear_ratio(),
               r.youngs_modulus, r.poisson_ratio, r.tensile_strength, r.ucs, targets.ucs,
               fmt::join(a.seeds, ","), fmt::join(r.final_step.seed_youngs_modulus, ","),
               fmt::join(r.final_step.seed_poisson_ratio, ","),
               fmt::join(r.final_step.seed_tensile_strength, ","),
               fmt::join(r.final_step.seed_ucs, ","), seconds_since(t0));
  } else {
    fmt::print("{} after {} iterations ({:.0f} s)\n", r.converged ? "converged" : "NOT converged",
               r.history.size(), seconds_since(t0));
    if (r.ucs_limited) {
      fmt::print("UCS target {:.4g} MPa out of reach: UCS/T stopped growing with tau_c/sigma_c;"
                 " the smallest ratio within the UCS tolerance of the best is held\n",
                 targets.ucs / 1e6);
    }
    fmt::print("found: E_c = E_b = {:.17g} Pa, kappa = kappa_b = {:.17g}\n", m.contact_modulus,
               m.stiffness_ratio);
    fmt::print("       sigma_c = {:.17g} Pa (sd {:.17g} Pa)\n", m.bond_tensile_mean,
               m.bond_tensile_std);
    fmt::print("       tau_c = {:.17g} Pa (sd {:.17g} Pa), tau_c/sigma_c = {:.17g}\n",
               m.bond_shear_mean, m.bond_shear_std, r.final_step.shear_ratio());
    fmt::print("achieved (mean of seeds {}): E {:.4g} GPa, nu {:.4f}, T {:.4g} MPa, UCS {:.4g} MPa\n",
               fmt::join(a.seeds, ","), r.youngs_modulus / 1e9, r.poisson_ratio,
               r.tensile_strength / 1e6, r.ucs / 1e6);
    fmt::print("per seed: E (GPa) {}\n          nu       {}\n          T (MPa)  {}\n",
               seed_list(r.final_step.seed_youngs_modulus, 1e9, 3),
               seed_list(r.final_step.seed_poisson_ratio, 1.0, 3),
               seed_list(r.final_step.seed_tensile_strength, 1e6, 3));
    if (!r.final_step.seed_ucs.empty()) {
      fmt::print("          UCS (MPa) {}\n", seed_list(r.final_step.seed_ucs, 1e6, 3));
    }
  }
  return r.converged ? kExitOk : kExitRuntime;
}

}  // namespace

void add_labtest(CLI::App& app, Outcome& outcome) {
  static LabArgs a;
  CLI::App* sub = app.add_subcommand(
      "labtest",
      "Virtual lab tests (uniaxial compression, direct tension, toughness, permeability) on a "
      "fresh specimen");
  add_common(sub, a);
  sub->add_option("--test", a.test,
                  "Which test: ucs, tension, toughness (notched direct tension), all (those "
                  "three), or permeability (fluid network unloaded and under --sigma-x/-y)")
      ->check(CLI::IsMember({"ucs", "tension", "toughness", "all", "permeability"}))
      ->capture_default_str();
  sub->add_option("--seed", a.seed, "Genesis seed")->capture_default_str();
  sub->add_option("--curve", a.curve,
                  "Write the compression test's stress-strain curve to this CSV file");
  sub->add_option("--notch", a.notch,
                  "Toughness test: notch half-length as a fraction of the specimen width (the width "
                  "correction assumes a strip taller than wide; keep 0.2 on a square specimen)")
      ->check(CLI::Range(0.05, 0.4))
      ->capture_default_str();
  sub->add_option("--lateral", a.lateral,
                  "Tension and toughness tests: lateral compressive stress in MPa, held by servo "
                  "walls on the faces parallel to the load")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--sigma-x", a.sigma_x,
                  "Permeability test: confining stress on the walls normal to x, MPa (default: "
                  "the material's preset, 10 for lab)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--sigma-y", a.sigma_y,
                  "Permeability test: confining stress on the walls normal to y, MPa (default: "
                  "the material's preset, 5 for lab)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--permeability-md", a.permeability_md,
                  "Permeability test: target permeability in mD that sets the residual aperture "
                  "w0 (default: the material's preset, 0.021 for lab)")
      ->check(CLI::PositiveNumber);
  sub->callback([&outcome] { outcome.exit_code = run_labtest(a); });
}

void add_calibrate(CLI::App& app, Outcome& outcome) {
  static CalArgs a;
  CLI::App* sub = app.add_subcommand(
      "calibrate", "Search micro-parameters so virtual lab tests meet macro targets");
  add_common(sub, a);
  sub->add_option("--E", a.target_e, "Target Young's modulus in GPa (default: the set's)");
  sub->add_option("--nu", a.target_nu, "Target Poisson ratio");
  sub->add_option("--T", a.target_t, "Target tensile strength in MPa");
  sub->add_option("--ucs", a.target_ucs,
                  "Target UCS in MPa, met with the bond shear-to-tensile strength ratio (default: "
                  "the set's, 28.5 for lab; none for field; 0: no UCS target, ratio unchanged)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--shear-ratio", a.shear_ratio,
                  "Starting bond shear-to-tensile strength ratio tau_c/sigma_c (default: the set's)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--iterations", a.iterations, "Most iterations")->check(CLI::Range(1, 50))
      ->capture_default_str();
  sub->add_option("--seeds", a.seeds,
                  "Genesis seeds of the packings whose mean meets the targets (comma list)")
      ->delimiter(',')
      ->capture_default_str();
  sub->callback([&outcome] { outcome.exit_code = run_calibrate(a); });
}

}  // namespace fracmap::cli
