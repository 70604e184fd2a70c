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

double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

// with_ucs: also the compression test to failure (the ratio lever's measure).
CalibrationStep evaluate(const std::vector<Specimen>& packings, const Material& m,
                         const CalibrationOptions& o, bool with_ucs) {
  CalibrationStep step;
  step.material = m;
  for (const Specimen& p : packings) {
    Specimen s = with_material(p, m);
    ElasticTensile r = elastic_and_tension(s, o.lab, o.elastic_strain);
    step.seed_youngs_modulus.push_back(r.elastic.youngs_modulus);
    step.seed_poisson_ratio.push_back(r.elastic.poisson_ratio);
    step.seed_tensile_strength.push_back(r.tension.tensile_strength);
    if (with_ucs) step.seed_ucs.push_back(uniaxial_test(s, o.lab).ucs);
  }
  step.youngs_modulus = mean(step.seed_youngs_modulus);
  step.poisson_ratio = mean(step.seed_poisson_ratio);
  step.tensile_strength = mean(step.seed_tensile_strength);
  step.ucs = mean(step.seed_ucs);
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
  const bool ucs_lever = targets.ucs > 0.0;
  auto ok_e = [&](const CalibrationStep& s) {
    return std::fabs(s.youngs_modulus / targets.youngs_modulus - 1.0) <= o.tolerance_modulus;
  };
  auto ok_nu = [&](const CalibrationStep& s) {
    return std::fabs(s.poisson_ratio - targets.poisson_ratio) <= o.tolerance_poisson;
  };
  auto ok_t = [&](const CalibrationStep& s) {
    return std::fabs(s.tensile_strength / targets.tensile_strength - 1.0) <= o.tolerance_tensile;
  };
  auto ok_ucs = [&](const CalibrationStep& s) {
    return !ucs_lever || std::fabs(s.ucs / targets.ucs - 1.0) <= o.tolerance_ucs;
  };
  auto q_of = [](const CalibrationStep& s) { return s.ucs / std::max(s.tensile_strength, 1.0); };
  const double q_target = ucs_lever ? targets.ucs / targets.tensile_strength : 0.0;
  std::size_t found = 0;  // index of the found set in the history
  int flat_steps = 0;     // consecutive flat secants of the ratio lever
  for (int it = 0; it < o.max_iterations; ++it) {
    CalibrationStep step = evaluate(packings, m, o, ucs_lever);
    r.history.push_back(step);
    found = r.history.size() - 1;
    if (progress) progress(step);
    const bool three = ok_e(step) && ok_nu(step) && ok_t(step);
    if (three && (ok_ucs(step) || r.ucs_limited)) {
      r.converged = ok_ucs(step);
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
    double kappa_new = ok_nu(step) ? kappa : kappa + (targets.poisson_ratio - step.poisson_ratio) / slope;
    kappa_new = std::clamp(kappa_new, std::max(1.0, 0.5 * kappa), 2.0 * kappa);
    double e_scale = targets.youngs_modulus / std::max(step.youngs_modulus, 1.0) *
                     hex_modulus_factor(kappa) / hex_modulus_factor(kappa_new);
    double t_scale = targets.tensile_strength / std::max(step.tensile_strength, 1.0);
    // Shear-to-tensile ratio: secant on q = UCS/T against tau_c/sigma_c. q
    // does not change when all strengths scale together, so the ratio meets
    // UCS/T and t_scale then meets T (and with it UCS). Before two ratios
    // are known, q is taken proportional to the ratio (shear-governed failure).
    double ratio = step.shear_ratio();
    double ratio_new = ratio;
    if (ucs_lever && !ok_ucs(step) && !r.ucs_limited) {
      double q = q_of(step);
      double q_slope = q / ratio;
      for (std::size_t h = r.history.size() - 1; h-- > 0;) {  // latest other ratio
        const CalibrationStep& a = r.history[h];
        double dr = ratio - a.shear_ratio();
        if (std::fabs(dr) <= 1e-6) continue;
        q_slope = (q - q_of(a)) / dr;
        break;
      }
      // A flat secant (d ln q / d ln ratio < 0.05) is first checked with a
      // doubled ratio: on one packing UCS can stay flat over a short step and
      // rise further on (0017, standard: 22.3 MPa at 1 and 1.27, 25.0 at 2.43).
      const bool flat = q_slope * ratio / q < 0.05;
      flat_steps = flat ? flat_steps + 1 : 0;
      if (!flat) {
        ratio_new = ratio + (q_target - q) / q_slope;
        ratio_new = std::clamp(ratio_new, 0.5 * ratio, std::min(2.0 * ratio, o.max_shear_ratio));
      } else if (flat_steps == 1 && ratio < o.max_shear_ratio) {
        ratio_new = std::min(2.0 * ratio, o.max_shear_ratio);
      } else {
        // The lever is spent (two flat secants: the bonds of the compression
        // test now break in tension, 0017). Hold the smallest ratio whose q
        // is within the UCS tolerance of the q nearest its target: more shear
        // strength buys less UCS than the tolerance there, and suppresses the
        // shear cracks that arrest is made of.
        r.ucs_limited = true;
        std::size_t nearest = found;
        for (std::size_t h = 0; h < r.history.size(); ++h) {
          if (std::fabs(q_of(r.history[h]) - q_target) < std::fabs(q_of(r.history[nearest]) - q_target)) {
            nearest = h;
          }
        }
        std::size_t held = nearest;
        for (std::size_t h = 0; h < r.history.size(); ++h) {
          const CalibrationStep& a = r.history[h];
          if (std::fabs(q_of(a) / q_of(r.history[nearest]) - 1.0) <= o.tolerance_ucs &&
              a.shear_ratio() < r.history[held].shear_ratio()) {
            held = h;
          }
        }
        const CalibrationStep& a = r.history[held];
        if (ok_e(a) && ok_nu(a) && ok_t(a)) {  // that step is the set
          found = held;
          break;
        }
        ratio_new = a.shear_ratio();
      }
    }
    m.stiffness_ratio = m.bond_stiffness_ratio = kappa_new;
    m.contact_modulus *= e_scale;
    m.bond_modulus = m.contact_modulus;
    m.bond_tensile_mean *= t_scale;
    m.bond_tensile_std *= t_scale;
    if (ratio_new != ratio) {  // shear strengths keep the tensile ones' std/mean
      m.bond_shear_mean = ratio_new * m.bond_tensile_mean;
      m.bond_shear_std = ratio_new * m.bond_tensile_std;
    } else {
      m.bond_shear_mean *= t_scale;
      m.bond_shear_std *= t_scale;
    }
  }
  const CalibrationStep& best = r.history[found];
  r.material = best.material;
  r.youngs_modulus = best.youngs_modulus;
  r.poisson_ratio = best.poisson_ratio;
  r.tensile_strength = best.tensile_strength;
  r.final_step = best;
  if (ucs_lever) {
    r.ucs = best.ucs;
  } else {
    double ucs = 0.0;
    for (const Specimen& p : packings) ucs += uniaxial_test(with_material(p, r.material), o.lab).ucs;
    r.ucs = ucs / static_cast<double>(packings.size());
  }
  return r;
}

}  // namespace fracmap::engine
