#pragma once
// Scene: the constant model of one simulation (material, specimen,
// confinement, borehole, pre-fractures, fluid, injection, numerics, outputs).
// SI units throughout (m, kg, s, N, Pa, rad); 2D with out-of-plane thickness
// `thickness` (1 m unless stated). Compression is positive for in-situ
// stresses. Studies and scene files convert their units to these once.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/analysis.h"

namespace fracmap::engine {

// Micro-parameters of the bonded-particle model (PHYSICS.md section 1).
struct Material {
  double density = 2650.0;              // kg/m^3, grain density rho
  double contact_modulus = 4.0e9;       // Pa, E_c: K_n = A*E_c/L
  double stiffness_ratio = 2.5;         // -, kappa = K_n/K_s of contacts
  double friction = 0.5;                // -, Coulomb coefficient mu
  double bond_modulus = 4.0e9;          // Pa, E_b: kn_b = E_b/(rA+rB)
  double bond_stiffness_ratio = 2.5;    // -, kappa_b = kn_b/ks_b
  double bond_radius_ratio = 1.0;       // -, lambda: R = lambda*min(rA, rB)
  double bond_tensile_mean = 10.0e6;    // Pa, sigma_c mean
  double bond_tensile_std = 2.0e6;      // Pa, sigma_c standard deviation
  double bond_shear_mean = 10.0e6;      // Pa, tau_c mean
  double bond_shear_std = 2.0e6;        // Pa, tau_c standard deviation
};

// One piece of a graded specimen's fine region (docs/decisions/0036): the
// points within `margin` of a rectangle of half sizes (half_length along
// theta, half_width across) centred at (cx, cy), specimen coordinates. A
// segment is a rectangle of half_width 0, a disk one of zero size.
struct FineShape {
  double cx = 0.0, cy = 0.0;            // m
  double theta = 0.0;                   // rad
  double half_length = 0.0;             // m
  double half_width = 0.0;              // m
  double margin = 0.0;                  // m
};

// Graded specimen: the least radius r_min(x) is radius_min in the fine region
// and grows smoothly with the distance d from it to ratio*radius_min at
// d = transition; radii are drawn in [r_min(x), r_g*r_min(x)]. ratio 1 is a
// uniform specimen, which keeps its bytes and cache key.
struct Grading {
  double ratio = 1.0;                   // -, R: coarse r_min over fine r_min (scenes: at most 4)
  double transition = 0.04;             // m, distance over which r_min grows to R*r_min
  double margin = 2.0;                  // -, default region's margin, in units of the largest L_h
  // m, the fine region as a rectangle [min, max] along x and y from the box
  // centre; both empty: the default region (grading.h)
  std::vector<double> box_x, box_y;
  // The fine region genesis reads, resolved from the scene (grading.h).
  std::vector<FineShape> fine;
  bool graded() const { return ratio > 1.0; }
};

// What genesis needs to build a consolidated specimen. The geometry depends
// only on this struct (genesis runs in a reference material and the
// consolidation stress is given relative to E_c, so every material sees the
// same packing); bond strengths come from the material. A specimen is
// cached by the hash of (material, spec).
struct SpecimenSpec {
  double width = 0.3;                   // m, box size along x
  double height = 0.3;                  // m, box size along y
  double radius_min = 2.0e-3;           // m, r_min
  double radius_ratio = 2.0;            // -, r_g = r_max/r_min
  double porosity = 0.16;               // -, target 2D porosity after expansion
  double consolidation_strain = 1.2e-4; // -, isotropic stress installed before bonding, over E_c
  double bond_gap = 0.05;               // -, bonds join pairs with gap < bond_gap*r_min
  std::uint64_t seed = 1;               // genesis seed (counter-based generator)
  Grading grading;                      // uniform unless grading.ratio > 1
};

// A natural fracture, modelled as a weak, permeable band (PHYSICS.md 2).
struct PreFracture {
  double theta = 1.0471975511965976;    // rad, angle to the x axis (sigma_H direction)
  double distance = 0.04;               // m, L_d: centre along +x from the borehole
  double half_length = 0.04;            // m, L_h
  double thickness = 0.005;             // m, L_t
  double strength_ratio = 0.5;          // -, alpha: bond strengths times alpha
  // -, the tensile strength alone times this as well (1: the reference's
  // "strengths times alpha"; decision 0035's diagnostic lever)
  double tensile_factor = 1.0;
  double aperture_ratio = 2.0;          // -, beta: residual aperture times beta
  // The band's centre line as a smooth joint (joints.h, decision 0043): the
  // pairs straddling it slide along it. Off: the reference's band only.
  bool smooth_joint = false;
  // With smooth_joint: the joint's own pairs start unbonded, a cohesionless
  // interface with the contacts' friction (decision 0043's second test).
  bool joint_cohesionless = false;
};

struct Fluid {
  double viscosity = 0.135;             // Pa*s, mu
  double bulk_modulus = 10.0e9;         // Pa, K_f
  // m^2, specified intact permeability k: w0 = (12 k A / sum L)^(1/3), the
  // reference's formula over unloaded apertures (fluid.h)
  double permeability = 0.1 * 9.869233e-16;
  double aperture_force = 0.0;          // N, F0 of w = w0*F0/(F+F0); 0: mean F of the pressed pairs at start
  bool drained_boundary = false;        // outer boundary P = 0 instead of sealed
  // Pressure clamped at 0 (the fluid cavitates) only when the scene asks;
  // the reference's equation has no clamp. The presets ask: suction blew up
  // the standard laboratory scenes (decision 0015).
  bool cavitation = false;
};

enum class InjectionMode { rate, pressure };
// When the injection phase ends: after `duration`, or once every
// pre-fracture's class has its evidence (docs/decisions/0016), with
// `duration` as the cap.
enum class InjectionUntil { duration, decided };

struct Injection {
  InjectionMode mode = InjectionMode::rate;
  double rate = 1.0e-6;                 // m^3/s per metre of thickness, q_i
  double pressure = 0.0;                // Pa, borehole pressure in pressure mode
  double duration = 3.0;                // s, injected time (run length, or the cap)
  InjectionUntil until = InjectionUntil::duration;
};

struct Numerics {
  double timestep_safety = 0.8;         // -, dt = safety*critical
  double fixed_timestep = 0.0;          // s, >0 forces dt (health checks still apply)
  double mass_scaling = 1.0;            // -, factor s >= 1 on m and I
  // -, time scaling s >= 1 of the injection phase: rate x s, viscosity / s,
  // simulated for duration / s. Exact for the fluid equations and the
  // fracture regime (injected volume, KGD length and net pressure, leak-off
  // length are unchanged); approximate only in the grains' inertia
  // (loading is s times faster). Outputs are reported in injected time
  // (simulated time x s) except event durations, which stay mechanical.
  double time_scale = 1.0;
  double damping_preparation = 0.7;     // -, local damping while equilibrating
  double damping_injection = 0.05;      // -, local damping during injection
  int threads = 1;                      // intra-run threads (results do not depend on it)
};

struct Outputs {
  std::vector<double> snapshot_times;   // s of injected time
  double timeseries_interval = 0.01;    // s, cadence of the time series
  bool seismicity = true;               // cluster cracks into events
  bool energy = true;                   // full energy bookkeeping
};

struct Scene {
  std::string name;                     // preset or file it came from
  Material material;
  SpecimenSpec specimen;
  double thickness = 1.0;               // m, out-of-plane t
  double sigma_H = 10.0e6;              // Pa, on the walls normal to x
  double sigma_h = 5.0e6;               // Pa, on the walls normal to y
  // The four walls absorb the waves that reach them (viscous boundary,
  // walls.h) from the injection's start; false: they reflect as the servo's
  // constant stress makes them (a free surface).
  bool absorbing_walls = false;
  double borehole_radius = 0.0;         // m, r_bh; 0 = no borehole
  std::vector<PreFracture> prefractures;
  bool inject = true;                   // false: no fluid network is built
  Fluid fluid;
  Injection injection;
  Numerics numerics;
  Outputs outputs;
  Analysis analysis;                    // event clustering and classification settings
};

}  // namespace fracmap::engine
