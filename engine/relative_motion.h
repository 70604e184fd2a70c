#pragma once
// Relative motion of a pair at its contact point, shared by the contact
// law (contacts.cpp) and the bond law (bond_law.h).
#include <cstdint>

namespace fracmap::engine {

// Relative velocity of b against a at the contact point, split into the
// normal (separating > 0) and tangential components.
struct RelativeMotion {
  double vn, vt;
};

// Velocity arrays are passed raw so that the hot loops keep them in
// registers (see contact_forces).
struct Velocities {
  const double* __restrict vx;
  const double* __restrict vy;
  const double* __restrict omega;
};

inline RelativeMotion relative_motion(const Velocities& v, std::uint32_t i, std::uint32_t j,
                                      double nx, double ny, double la, double lb) {
  double vax = v.vx[i] - v.omega[i] * la * ny;
  double vay = v.vy[i] + v.omega[i] * la * nx;
  double vbx = v.vx[j] + v.omega[j] * lb * ny;
  double vby = v.vy[j] - v.omega[j] * lb * nx;
  double rx = vbx - vax, ry = vby - vay;
  return {rx * nx + ry * ny, -rx * ny + ry * nx};
}

}  // namespace fracmap::engine
