#pragma once
// Contacts: the Verlet pair list (pairs closer than r_a + r_b + skin),
// sorted by (a, b) with a < b. A pair is an active contact while the disks
// overlap; its shear force is the history carried across steps and across
// list rebuilds. Forces are written per slot (force on b; a gets minus it)
// and gathered per particle in a fixed order.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/slot_load.h"

namespace fracmap::engine {

struct Contacts {
  std::vector<std::uint32_t> a, b;   // particle indices, a < b
  std::vector<double> fs;            // N, shear force along t = (-n_y, n_x), history
  std::vector<double> fn;            // N, normal force this step (compression > 0; 0 apart)
  std::vector<double> kn;            // N/m, K_n = A*E_c/L, set at the rebuild (radii
                                     // change only with one)
  std::vector<SlotLoad> load;        // force on b (on a: minus) and moments, this step
  std::vector<double> slip_work;     // J, friction dissipated this step
  std::vector<std::uint8_t> touching;// 1 while overlapping (carried across rebuilds)
  std::vector<std::int32_t> bond;    // index of the pair's bond in Bonds, -1 if none
  // Smooth joints (joints.h), only when the world has any (else empty):
  std::vector<std::int8_t> joint;    // joint_code of the pair, -1 if it straddles none
  std::vector<double> un;            // m, a joint pair's overlap along the joint normal
                                     // (history, carried across rebuilds)

  // Per-particle incidence (CSR, rebuilt with the list): contacts where the
  // particle is `a` are the contiguous range [first_a[i], first_a[i+1]);
  // those where it is `b` are as_b[first_b[i] .. first_b[i+1]).
  std::vector<std::uint32_t> first_a, first_b, as_b;

  std::size_t size() const { return a.size(); }
};

// Linear contact law with Coulomb friction (PHYSICS.md 1) for one pair.
// Inputs are the pair's geometry and relative motion; outputs the normal
// force (compression > 0), the updated shear force and the slip work.
struct ContactLaw {
  double kn;        // N/m, K_n = A*E_c/L
  double ks;        // N/m, K_s = K_n/kappa
  double friction;  // -, mu
};

// K_n = A*E_c/L of two disks: A = 2 min(r_a, r_b) t, L = r_a + r_b.
inline double contact_stiffness(double ra, double rb, double thickness, double modulus) {
  return 2.0 * std::min(ra, rb) * thickness * modulus / (ra + rb);
}

// Normal force of the law for a pair in contact (overlap > 0), compression
// > 0. contact_law and the fluid's aperture law (pair_state, fluid_flow.cpp)
// both take it from here; each tests for contact in its own way (an early
// return; a select, as the sign of a pipe's gap is a coin toss).
inline double contact_normal_force(double kn, double overlap) { return kn * overlap; }

struct ContactResult {
  double fn;         // N
  double fs;         // N
  double slip_work;  // J
};

// overlap: r_a + r_b - distance (> 0 in contact); vt: tangential relative
// velocity of b against a at the contact point; fs_old: shear history.
inline ContactResult contact_law(const ContactLaw& law, double overlap, double vt, double fs_old,
                                 double dt) {
  ContactResult r{0.0, 0.0, 0.0};
  if (overlap <= 0.0) return r;
  r.fn = contact_normal_force(law.kn, overlap);
  double trial = fs_old - law.ks * vt * dt;
  double cap = law.friction * r.fn;
  // fabs and copysign, not a test of the sign: the sign of the shear force
  // is a coin toss, and a mispredicted branch costs more than the pair's
  // arithmetic. Same values (mag only matters where it exceeds cap >= 0).
  double mag = std::fabs(trial);
  if (mag > cap) {
    r.fs = std::copysign(cap, trial);
    r.slip_work = cap * (mag - cap) / law.ks;
  } else {
    r.fs = trial;
  }
  return r;
}

}  // namespace fracmap::engine
