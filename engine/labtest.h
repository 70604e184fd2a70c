#pragma once
// Virtual laboratory tests on bonded specimens: uniaxial compression
// (E, nu, UCS from the stress-strain curve) and direct tension (tensile
// strength = peak force / (width t), the grips being the top and bottom
// layers of particles moved apart at a set velocity). Quasi-static: platens move at a
// strain rate low against the wave transit time, with local damping.
#include <cstdint>
#include <vector>

#include "engine/fluid.h"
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

// Permeability test (PHYSICS.md 2 and 5): the fluid network's permeability
// on the specimen as made and under servo confinement.
struct PermeabilityOptions {
  int threads = 1;
  double damping = 0.7;          // -, local damping while the walls load
  double sigma_x = 10.0e6;       // Pa, confining stress on the walls normal to x
  double sigma_y = 5.0e6;        // Pa, on the walls normal to y
  double permeability = 0.1 * 9.869233e-16;  // m^2, target k that w0 is built from (lab: 0.1 md)
  double viscosity = 0.135;      // Pa*s
  double bulk_modulus = 10.0e9;  // Pa
  double aperture_force = 0.0;   // N, F0; 0: set at each build from the forces there
};

// One network, measured.
struct PermeabilityState {
  double formula = 0.0;          // m^2, reference formula (1/(12 A)) sum L w^3
  double specified = 0.0;        // m^2, the same formula with every pipe at w0 (no force)
  double darcy_x = 0.0, darcy_y = 0.0;      // m^2, measured Darcy flow along x and y
  double network_x = 0.0, network_y = 0.0;  // m^2, affine estimate (FluidNetwork::network_permeability)
  double residual_aperture = 0.0;  // m, w0
  double aperture_force = 0.0;     // N, F0
  double stress_x = 0.0, stress_y = 0.0;  // Pa, wall stresses of the state
  std::size_t pipes = 0, domains = 0;     // pipes between two domains; domains
  double darcy() const { return 0.5 * (darcy_x + darcy_y); }
};

// Which state is the reference's: it sets w0 from the specified k (the
// formula with every pipe at w0, i.e. no force) and reports the loaded k of
// that network under confinement, 0.1 -> 0.021 mD. The ratio is that of
// apertures w0 F0/(F + F0) with F0 of the order of the mean loaded force,
// which is what `loaded` does (and what simulate() does for a scene: build
// after confinement, F0 from the confined forces); `loaded.specified` is
// then the reference's specified value and `loaded.formula` its loaded
// one. `carried` keeps the genesis F0 (several times below the mean force at
// 10 MPa), so its apertures close much further: the same network, another law.
// Darcy against the affine estimate network_x/y: equal (5 %) where the
// apertures are uniform; below it where they vary (the affine field is an
// upper bound: flow avoids the narrow pipes), so the formula is then more
// than twice the Darcy value.
struct PermeabilityResult {
  PermeabilityState unloaded;  // built on the specimen as made (genesis stress)
  PermeabilityState loaded;    // built on the confined specimen: the scene's procedure
  PermeabilityState carried;   // the unloaded build (its w0, F0) rebuilt under confinement
  std::size_t particles = 0;
  std::uint64_t steps = 0;     // mechanical steps (settling, then confinement)
  RunStatus status = RunStatus::ok;
};

PermeabilityResult permeability_test(const Specimen& specimen, const PermeabilityOptions& options);

// Darcy permeability of `net` along x or y, m^2, on the world as it stands
// (no mechanical step): the domains within three r_max of the network's
// two faces normal to the axis are held at 1e5 Pa and 0, the steady state
// comes from implicit steps, and k = flux across the mid line * mu /
// (gradient * height), height = network area / extent along the axis.
// Leaves the steady pressures in `net` with `held` cleared, and zeroes the
// pressure forces it wrote into the particles.
double darcy_permeability(World& w, FluidNetwork& net, bool along_x);

// Leak-off from an open slot (the open-fractures issue, decisions 0015 and
// 0021). A slot of half-length L through a borehole of radius r_bh is cut
// from the fixed specimen (disks whose centres lie within `cut` smallest
// radii of its line are removed); its one domain is held at `pressure` and
// the fluid it loses into the uniform network (F0 huge: every pipe at w0) is
// V(t), the volume injected to hold it less what the slot itself stores by
// compression. Carter's 1D law, V = 2 C P sqrt(t) with P the wetted
// perimeter, holds while the diffusion length sqrt(D t) is short against the
// slot and long against a pore. The window is given in diffusion lengths, D
// the rock's diffusivity around the slot (the slot's own pipes, which span
// from its centroid, left out).
struct LeakOffOptions {
  double half_length = 8e-3;    // m, L
  double borehole_radius = 2e-3;// m, r_bh
  double cut = 1.0;             // -, slot half-height in smallest radii
  double length_lo = 2e-3;      // m, window start (diffusion length)
  double length_hi = 5e-3;      // m, window end
  double pressure = 1e5;        // Pa, held in the slot
  int steps = 800;              // fluid steps over [0, t_hi]
};

struct LeakOffResult {
  double slope = 0.0;           // -, d log V / d log t over the window
  double coefficient = 0.0;     // m/s^1/2, V / (P sqrt t) at the window's end
  double perimeter = 0.0;       // m, the slot domain's wetted perimeter
  double diffusivity = 0.0;     // m^2/s, D = k K_f / (mu phi) of the rock
  // Local slopes over four equal parts of the window in t, with the
  // diffusion length where each starts (m): how the slope nears 1/2.
  double part_slope[4] = {0.0, 0.0, 0.0, 0.0};
  double part_length[4] = {0.0, 0.0, 0.0, 0.0};
  bool ok = false;              // the slot is a domain and every step converged
};

LeakOffResult leak_off_test(const Specimen& specimen, const LeakOffOptions& options);

// Least-squares slope of y against x.
double fit_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace fracmap::engine
