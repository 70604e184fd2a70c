#pragma once
// Calibration: searches the micro-parameters (contact and bond modulus,
// stiffness ratio, bond strengths) so that virtual lab tests meet macro
// targets. E scales with E_c = E_b, nu grows with kappa = kappa_b, and the
// tensile strength scales with the bond strengths: each iteration runs the
// tests on a fresh specimen and corrects the three levers (secant steps).
#include <functional>
#include <vector>

#include "engine/labtest.h"

namespace fracmap::engine {

struct CalibrationTargets {
  double youngs_modulus = 8.3e9;    // Pa
  double poisson_ratio = 0.23;      // -
  double tensile_strength = 6.4e6;  // Pa
};

struct CalibrationOptions {
  SpecimenSpec specimen;            // lab specimen (resolution, shape, seed)
  LabOptions lab;
  int max_iterations = 8;
  double tolerance_modulus = 0.03;  // -, relative
  double tolerance_poisson = 0.01;  // -, absolute
  double tolerance_tensile = 0.04;  // -, relative
  double elastic_strain = 4e-4;     // -, strain of the elastic test
};

struct CalibrationStep {
  Material material;
  double youngs_modulus = 0.0, poisson_ratio = 0.0, tensile_strength = 0.0;
};

struct CalibrationResult {
  Material material;                // the found set
  double youngs_modulus = 0.0, poisson_ratio = 0.0, tensile_strength = 0.0;
  double ucs = 0.0;                 // from a full compression test of the found set
  bool converged = false;
  std::vector<CalibrationStep> history;
};

// `progress`, when set, is called after each iteration (for the CLI).
CalibrationResult calibrate(const Material& start, const CalibrationTargets& targets,
                            const CalibrationOptions& options,
                            const std::function<void(const CalibrationStep&)>& progress = {});

}  // namespace fracmap::engine
