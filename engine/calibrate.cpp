#include "engine/calibrate.h"

#include <algorithm>
#include <cmath>

namespace fracmap::engine {

namespace {

// E of an ideal hexagonal packing per E_c (PHYSICS.md 1): used only for
// the shape of E against kappa when kappa moves.
double hex_modulus_factor(double kappa) {
  double ks = 1.0 / kappa;
  return 2.0 * std::sqrt(3.0) * (1.0 + ks) / (3.0 + ks);
}

CalibrationStep evaluate(const std::vector<Specimen>& packings, const Material& m,
                         const CalibrationOptions& o) {
  CalibrationStep step{m, 0.0, 0.0, 0.0, {}, {}, {}};
  for (const Specimen& p : packings) {
    ElasticTensile r = elastic_and_tension(with_material(p, m), o.lab, o.elastic_strain);
    step.seed_youngs_modulus.push_back(r.elastic.youngs_modulus);
    step.seed_poisson_ratio.push_back(r.elastic.poisson_ratio);
    step.seed_tensile_strength.push_back(r.tension.tensile_strength);
  }
  auto mean = [](const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v) sum += x;
    return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
  };
  step.youngs_modulus = mean(step.seed_youngs_modulus);
  step.poisson_ratio = mean(step.seed_poisson_ratio);
  step.tensile_strength = mean(step.seed_tensile_strength);
  return step;
}

}  // namespace

CalibrationResult calibrate(const Material& start, const CalibrationTargets& targets,
                            const CalibrationOptions& o,
                            const std::function<void(const CalibrationStep&)>& progress) {
  CalibrationResult r;
  Material m = start;
  m.bond_modulus = m.contact_modulus;
  m.bond_stiffness_ratio = m.stiffness_ratio;
  // The search runs on fixed packings so that the response is smooth in
  // the levers. Genesis makes the geometry in a fixed reference material
  // (decision 0003), so a fresh genesis with the found set gives the same
  // packings; only the bond strengths are rescaled (with_material).
  GenesisOptions g;
  g.threads = o.lab.threads;
  std::vector<std::uint64_t> seeds = o.seeds;
  if (seeds.empty()) seeds.push_back(o.specimen.seed);
  std::vector<Specimen> packings;
  for (std::uint64_t seed : seeds) {
    SpecimenSpec spec = o.specimen;
    spec.seed = seed;
    packings.push_back(make_specimen(m, spec, g));
  }
  for (int it = 0; it < o.max_iterations; ++it) {
    CalibrationStep step = evaluate(packings, m, o);
    r.history.push_back(step);
    if (progress) progress(step);
    bool ok_e = std::fabs(step.youngs_modulus / targets.youngs_modulus - 1.0) <= o.tolerance_modulus;
    bool ok_nu = std::fabs(step.poisson_ratio - targets.poisson_ratio) <= o.tolerance_poisson;
    bool ok_t = std::fabs(step.tensile_strength / targets.tensile_strength - 1.0) <= o.tolerance_tensile;
    if (ok_e && ok_nu && ok_t) {
      r.converged = true;
      break;
    }
    // Stiffness ratio: secant on the last two (kappa, nu), else the hexagonal slope.
    double kappa = m.stiffness_ratio;
    double slope = 4.0 / ((3.0 * kappa + 1.0) * (3.0 * kappa + 1.0));
    if (r.history.size() >= 2) {
      const CalibrationStep& a = r.history[r.history.size() - 2];
      double dk = kappa - a.material.stiffness_ratio;
      double dn = step.poisson_ratio - a.poisson_ratio;
      if (std::fabs(dk) > 1e-6 && dn / dk > 1e-4) slope = dn / dk;
    }
    double kappa_new = ok_nu ? kappa : kappa + (targets.poisson_ratio - step.poisson_ratio) / slope;
    kappa_new = std::clamp(kappa_new, std::max(1.0, 0.5 * kappa), 2.0 * kappa);
    double e_scale = targets.youngs_modulus / std::max(step.youngs_modulus, 1.0) *
                     hex_modulus_factor(kappa) / hex_modulus_factor(kappa_new);
    double t_scale = targets.tensile_strength / std::max(step.tensile_strength, 1.0);
    m.stiffness_ratio = m.bond_stiffness_ratio = kappa_new;
    m.contact_modulus *= e_scale;
    m.bond_modulus = m.contact_modulus;
    m.bond_tensile_mean *= t_scale;
    m.bond_tensile_std *= t_scale;
    m.bond_shear_mean *= t_scale;
    m.bond_shear_std *= t_scale;
  }
  const CalibrationStep& best = r.history.back();
  r.material = best.material;
  r.youngs_modulus = best.youngs_modulus;
  r.poisson_ratio = best.poisson_ratio;
  r.tensile_strength = best.tensile_strength;
  r.final_step = best;
  double ucs = 0.0;
  for (const Specimen& p : packings) ucs += uniaxial_test(with_material(p, r.material), o.lab).ucs;
  r.ucs = ucs / static_cast<double>(packings.size());
  return r;
}

}  // namespace fracmap::engine
