#pragma once
// Calibration: searches the micro-parameters (contact and bond modulus,
// stiffness ratio, bond strengths) so that virtual lab tests meet macro
// targets. E scales with E_c = E_b, nu grows with kappa = kappa_b, the
// tensile strength scales with the bond strengths, and UCS/T grows with the
// bond shear-to-tensile strength ratio tau_c/sigma_c: each iteration runs
// the tests and corrects the levers (secant steps). The ratio lever is on
// only where a UCS target is given (docs/decisions/0017). The tests run on an
// ensemble of packings (one per seed) and the targets are met by the
// ensemble mean: one ~1,500-particle packing scatters by ~0.01-0.03 in nu
// and ~5-9 % in E and T (docs/decisions/0011-calibration-ensemble.md).
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/labtest.h"

namespace fracmap::engine {

struct CalibrationTargets {
  double youngs_modulus = 8.3e9;    // Pa
  double poisson_ratio = 0.23;      // -
  double tensile_strength = 6.4e6;  // Pa
  double ucs = 0.0;                 // Pa, 0: unknown (tau_c/sigma_c is left as it is)
};

struct CalibrationOptions {
  SpecimenSpec specimen;            // lab specimen (resolution, shape; seed unless `seeds`)
  std::vector<std::uint64_t> seeds; // genesis seeds of the ensemble (empty: specimen.seed)
  LabOptions lab;
  int max_iterations = 8;
  double tolerance_modulus = 0.03;  // -, relative
  double tolerance_poisson = 0.01;  // -, absolute
  double tolerance_tensile = 0.04;  // -, relative
  // -, relative: about three standard errors of a 3-seed mean UCS on the
  // fast box (single packings scatter by ~3 %, 0017); the peak of a
  // compression curve is a noisier measure than T.
  double tolerance_ucs = 0.05;
  double max_shear_ratio = 8.0;     // -, bound of tau_c/sigma_c
  double elastic_strain = kElasticStrain;  // -, strain of the elastic test
};

// Ensemble means of one iteration, and the per-seed values behind them.
struct CalibrationStep {
  Material material;
  double youngs_modulus = 0.0, poisson_ratio = 0.0, tensile_strength = 0.0;
  double ucs = 0.0;  // Pa, full compression tests; measured only with a UCS target
  std::vector<double> seed_youngs_modulus, seed_poisson_ratio, seed_tensile_strength, seed_ucs;
  double shear_ratio() const { return material.bond_shear_mean / material.bond_tensile_mean; }
};

struct CalibrationResult {
  Material material;                // the found set
  double youngs_modulus = 0.0, poisson_ratio = 0.0, tensile_strength = 0.0;
  double ucs = 0.0;                 // Pa, mean of full compression tests of the found set
  CalibrationStep final_step;       // the found set's ensemble, per seed
  bool converged = false;           // every target met
  // The UCS target is out of reach of the ratio lever: UCS/T stopped growing
  // with tau_c/sigma_c; the set meets E, nu and T with the smallest ratio
  // tried whose UCS/T is within tolerance_ucs of the nearest to its target.
  bool ucs_limited = false;
  std::vector<CalibrationStep> history;
};

// `progress`, when set, is called after each iteration (for the CLI).
CalibrationResult calibrate(const Material& start, const CalibrationTargets& targets,
                            const CalibrationOptions& options,
                            const std::function<void(const CalibrationStep&)>& progress = {});

}  // namespace fracmap::engine
