#pragma once
// Virtual laboratory tests on bonded specimens: uniaxial compression
// (E, nu, UCS from the stress-strain curve) and direct tension (tensile
// strength = peak force / (width t), the grips being the top and bottom
// layers of particles moved apart at a set velocity). Quasi-static: platens move at a
// strain rate low against the wave transit time, with local damping.
#include <cstdint>
#include <vector>

#include "engine/genesis.h"
#include "engine/health.h"

namespace fracmap::engine {

struct LabOptions {
  int threads = 1;
  // -, platen strain rate times the transit time L/c (c = sqrt(E_c/rho)):
  // quasi-static well below 1e-4 at any specimen size; 0.2 /s on 0.3 m of
  // the laboratory material.
  double loading_rate = 3.5e-5;
  double damping = 0.7;           // -, local damping (quasi-static)
  double max_strain = 0.02;       // -, stop beyond this axial strain
  double post_peak_drop = 0.6;    // -, stop once stress falls below this fraction of peak
  double elastic_strain = 0.0;    // -, > 0: elastic test, bonds unbreakable, stop here
  std::uint64_t record_every = 50;// steps between curve points
  // m, > 0: direct tension with a central notch of this half-length normal
  // to the load (bonds across it removed before loading): fracture toughness.
  double notch_half_length = 0.0;
  // Pa, > 0: direct tension with the lateral faces held at this compressive
  // stress by servo walls (the stress parallel to a hydraulic fracture).
  double lateral_stress = 0.0;
};

struct CurvePoint {
  double axial_strain;    // -, compression positive
  double lateral_strain;  // -, expansion positive
  double axial_stress;    // Pa, compression positive
};

struct UniaxialResult {
  double youngs_modulus = 0.0;  // Pa, fit between 10% and 50% of peak stress
  double poisson_ratio = 0.0;   // -, same window
  double ucs = 0.0;             // Pa, peak axial stress (0 in an elastic test)
  double peak_strain = 0.0;     // -, axial strain at peak
  std::size_t particles = 0;
  std::size_t cracks_tensile = 0, cracks_shear = 0;
  std::uint64_t steps = 0;
  RunStatus status = RunStatus::ok;
  std::vector<CurvePoint> curve;
};

struct TensileResult {
  double tensile_strength = 0.0;  // Pa, F_peak/(width t)
  double peak_force = 0.0;        // N per metre of thickness
  double peak_strain = 0.0;       // -, axial strain at peak
  double width = 0.0;             // m
  double notch_half_length = 0.0; // m, a (0: plain direct tension)
  // Pa*m^1/2, notched test only: K_IC = sigma_peak sqrt(pi a sec(pi a / W))
  // (central crack in a strip of width W, Feddersen's width correction).
  double fracture_toughness = 0.0;
  std::size_t particles = 0;
  std::size_t cracks_tensile = 0, cracks_shear = 0;
  std::uint64_t steps = 0;
  RunStatus status = RunStatus::ok;
};

// Uniaxial compression of a rectangular specimen; lateral walls removed.
UniaxialResult uniaxial_test(const Specimen& specimen, const LabOptions& options);

// Direct tension: grips are the particles within two r_max of the top and
// bottom faces; lateral faces are free. With options.notch_half_length > 0
// the bonds crossing the central segment |x - x_c| < a, y = y_c are removed
// first, and the result carries K_IC.
TensileResult direct_tension_test(const Specimen& specimen, const LabOptions& options);

// The calibration's pair: elastic compression to kElasticStrain with bonds
// unbreakable (E, nu) and direct tension (T), both with `options`.
inline constexpr double kElasticStrain = 4e-4;  // -, strain of the elastic test
struct ElasticTensile {
  UniaxialResult elastic;
  TensileResult tension;
};
ElasticTensile elastic_and_tension(const Specimen& specimen, const LabOptions& options,
                                   double elastic_strain = kElasticStrain);

// Least-squares slope of y against x.
double fit_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace fracmap::engine
