#pragma once
// The material of the tests built from a few hand-placed disks
// (test_dynamics.cpp, test_joints.cpp): stiffnesses of a weak rock, no
// bond strength of its own (the tests give each bond theirs).
#include "engine/scene.h"

namespace fracmap::engine::testing {

inline Material pair_material() {
  Material m;
  m.density = 2000.0;
  m.contact_modulus = 1.0e9;
  m.bond_modulus = 2.0e9;
  m.stiffness_ratio = 2.0;
  m.bond_stiffness_ratio = 2.5;
  m.friction = 0.5;
  return m;
}

}  // namespace fracmap::engine::testing
