// The band's bonds (engine/simulation.h, mark_prefracture_bonds): strengths
// times alpha, the tensile one also times the tensile factor (decision 0035).
#include <gtest/gtest.h>

#include "engine/scene.h"
#include "engine/simulation.h"
#include "engine/world.h"

namespace fe = fracmap::engine;

namespace {

// Two bonded pairs along x: one with its contact point inside a band at
// theta 90 (x = 40 mm, 5 mm thick), one 20 mm from it.
void two_pairs(fe::World& w) {
  const double r = 1e-3;
  w.particles.add(39e-3, 0.0, r);
  w.particles.add(41e-3, 0.0, r);
  w.particles.add(59e-3, 0.0, r);
  w.particles.add(61e-3, 0.0, r);
  w.update_masses();
  w.add_bond(0, 1, 10e6, 20e6);
  w.add_bond(2, 3, 10e6, 20e6);
}

fe::Scene band_scene(double alpha, double tensile_factor) {
  fe::Scene s;
  fe::PreFracture pf;
  pf.theta = 1.5707963267948966;
  pf.distance = 40e-3;
  pf.half_length = 20e-3;
  pf.thickness = 5e-3;
  pf.strength_ratio = alpha;
  pf.tensile_factor = tensile_factor;
  s.prefractures = {pf};
  return s;
}

}  // namespace

TEST(PreFractureBonds, StrengthsTimesAlphaInTheBandOnly) {
  fe::World w(fe::Material{}, fe::WorldSettings{});
  two_pairs(w);
  EXPECT_EQ(fe::mark_prefracture_bonds(w, band_scene(0.5, 1.0), 0.0, 0.0), 1u);
  EXPECT_EQ(w.bonds.in_band[0], 1);
  EXPECT_DOUBLE_EQ(w.bonds.tensile_strength[0], 5e6);
  EXPECT_DOUBLE_EQ(w.bonds.shear_strength[0], 10e6);
  EXPECT_EQ(w.bonds.in_band[1], 0);
  EXPECT_DOUBLE_EQ(w.bonds.tensile_strength[1], 10e6);
  EXPECT_DOUBLE_EQ(w.bonds.shear_strength[1], 20e6);
}

TEST(PreFractureBonds, TensileFactorScalesTheTensileStrengthAlone) {
  fe::World w(fe::Material{}, fe::WorldSettings{});
  two_pairs(w);
  fe::mark_prefracture_bonds(w, band_scene(0.5, 2.0), 0.0, 0.0);
  EXPECT_DOUBLE_EQ(w.bonds.tensile_strength[0], 10e6);  // alpha x 2: the rock's
  EXPECT_DOUBLE_EQ(w.bonds.shear_strength[0], 10e6);    // alpha alone
  EXPECT_DOUBLE_EQ(w.bonds.tensile_strength[1], 10e6);
}
