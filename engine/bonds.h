#pragma once
// Parallel bonds (Potyondy & Cundall 2004, 2D form). A bond glues a pair
// at creation; it carries normal force, shear force and moment, updated
// incrementally from the relative motion, and breaks in tension or shear.
// After a break the pair is an ordinary frictional contact.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/slot_load.h"

namespace fracmap::engine {

enum class CrackType : std::uint8_t { tensile = 0, shear = 1 };

struct Bonds {
  std::vector<std::uint32_t> a, b;   // particle indices, a < b, sorted by (a, b)
  std::vector<double> radius;        // m, R = lambda*min(r_a, r_b)
  std::vector<double> kn, ks;        // Pa/m, stiffness per area: kn_b = E_b/(r_a+r_b)
  std::vector<double> tensile_strength;  // Pa, sigma_c of this bond
  std::vector<double> shear_strength;    // Pa, tau_c of this bond
  std::vector<double> fn;            // N, normal force (compression > 0)
  std::vector<double> fs;            // N, shear force along t
  std::vector<double> m;             // N*m, bending moment (acting on b)
  std::vector<std::uint8_t> at_strength; // 1 when sigma >= sigma_c or tau >= tau_c this step
  std::vector<SlotLoad> load;        // force on b (on a: minus) and moments, this step
  // Constants of each bond from radius, kn, ks and thickness
  // (update_constants), so the step does not recompute them.
  std::vector<double> stiff_n, stiff_s;  // N/m, kn*A and ks*A
  std::vector<double> stiff_m;           // N*m/rad, kn*I
  std::vector<double> area;              // m^2, A = 2 R t
  std::vector<double> inertia;           // m^4, I = (2/3) t R^3
  std::vector<double> inv_area;          // 1/m^2, 1/A (the break test's bound)
  std::vector<double> r_over_inertia;    // 1/m^3, R/I (the same)
  std::vector<std::uint8_t> intact;  // 1 until broken
  std::vector<std::uint8_t> in_band; // 1 if the bond touches a pre-fracture band

  // Per-particle incidence, as for contacts.
  std::vector<std::uint32_t> first_a, first_b, as_b;

  std::size_t size() const { return a.size(); }
  std::size_t intact_count() const;
  void resize(std::size_t n);
  // Recomputes the constants of bond k (after its radius or stiffness changed).
  void update_constants(std::size_t k, double thickness);
  // Rebuilds the per-particle incidence arrays for n particles.
  void build_incidence(std::size_t n_particles);
};

// Peak stresses at the bond edge (tension positive) and the break test.
struct BondStress {
  double sigma;  // Pa, -Fn/A + |M|*R/I
  double tau;    // Pa, |Fs|/A
};

inline BondStress bond_stress(double fn, double fs, double m, double radius, double thickness) {
  double area = 2.0 * radius * thickness;
  double inertia = (2.0 / 3.0) * thickness * radius * radius * radius;
  double am = m < 0.0 ? -m : m;
  double afs = fs < 0.0 ? -fs : fs;
  return {-fn / area + am * radius / inertia, afs / area};
}

// A break: its type is the criterion exceeded by the larger ratio.
struct Crack {
  double time;       // s
  double x, y;       // m, contact point
  double angle;      // rad, orientation of the crack (normal to the line of centres)
  double size;       // m, bond diameter 2R
  double energy;     // J, strain energy the bond held when it broke
  std::uint32_t a, b;  // particles
  std::uint32_t bond;  // bond index
  CrackType type;
  std::uint8_t in_band;  // 1 if the bond belonged to a pre-fracture band
};

}  // namespace fracmap::engine
