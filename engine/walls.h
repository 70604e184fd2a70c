#pragma once
// Four rigid, frictionless walls bounding the specimen. Walls 0/1 are normal
// to x (left/right, carry sigma_H), walls 2/3 normal to y (bottom/top, carry
// sigma_h). A wall is fixed, moves at a set velocity, or is servo-controlled
// to hold a target stress with a gain bounded by the stiffness of its
// contacts (PFC-style servo). A wall may also absorb: a viscous
// (Lysmer-Kuhlemeyer) boundary whose dashpots take the waves that reach it
// instead of reflecting them (decision 0037).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fracmap::engine {

enum class WallMode : std::uint8_t { fixed, velocity, servo };
enum WallSide : std::size_t { kLeft = 0, kRight = 1, kBottom = 2, kTop = 3 };

struct Walls {
  std::array<double, 4> pos{};       // m: x of left/right, y of bottom/top
  std::array<double, 4> vel{};       // m/s along +x or +y
  std::array<double, 4> force{};     // N, compressive normal force from particles this step
  std::array<double, 4> target{};    // Pa, servo target stress (compression > 0)
  std::array<WallMode, 4> mode{WallMode::fixed, WallMode::fixed, WallMode::fixed, WallMode::fixed};
  std::array<std::uint8_t, 4> active{1, 1, 1, 1};  // 0: the wall is removed
  std::array<int, 4> contacts{};        // particles touching each wall this step
  std::array<double, 4> pos_ref{};   // m, position at the last neighbour rebuild
  double stiffness = 0.0;            // N/m, K_w per particle contact (E_c*t)
  double servo_gain = 0.5;           // -, fraction of the force error closed per step
  double max_step = 0.0;             // m, largest wall move per step (bounds the servo)

  // Absorbing walls: a particle touching wall w gets the dashpot forces
  // -impedance_p L t v_n and -impedance_s L t v_t, v its velocity (the far
  // field is at rest, so not relative to the wall, which the servo moves with
  // the particles), L its share of the wall's length (the length times its
  // radius over the summed radii of the particles touching the wall, at
  // most its diameter), t the
  // thickness. Not part of force[]: the servo holds the confinement on the
  // springs, the dashpots act only while the particles move.
  std::array<std::uint8_t, 4> absorbing{0, 0, 0, 0};
  double impedance_p = 0.0;          // Pa s/m, rho c_p of the packing
  double impedance_s = 0.0;          // Pa s/m, rho c_s

  // Near-wall list, rebuilt with the neighbours: (particle, wall) entries
  // sorted by particle; and the per-particle wall force they produce.
  std::vector<std::uint32_t> near_particle;
  std::vector<std::uint8_t> near_wall;
  std::vector<double> particle_fx, particle_fy;  // N, wall force on each particle
  // Per near entry, this step: the dashpot force and the velocity it was
  // computed from (the energy's absorbed term needs both). Empty unless a
  // wall absorbs.
  std::vector<double> dashpot_fx, dashpot_fy, dashpot_vx, dashpot_vy;

  bool any_absorbing() const {
    return (absorbing[0] | absorbing[1] | absorbing[2] | absorbing[3]) != 0;
  }

  // Length of wall w between its two neighbours (the loaded length), m.
  double length(std::size_t w) const {
    return w < 2 ? pos[kTop] - pos[kBottom] : pos[kRight] - pos[kLeft];
  }
  // Inward velocity (into the specimen) of wall w, m/s.
  double inward_velocity(std::size_t w) const { return (w == kLeft || w == kBottom) ? vel[w] : -vel[w]; }
  void set_inward_velocity(std::size_t w, double v) { vel[w] = (w == kLeft || w == kBottom) ? v : -v; }
  // Stress on wall w, Pa.
  double stress(std::size_t w, double thickness) const {
    double len = length(w);
    return len > 0.0 ? force[w] / (len * thickness) : 0.0;
  }
};

}  // namespace fracmap::engine
