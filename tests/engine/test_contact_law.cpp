// Golden tests of the contact and parallel-bond laws on hand-built pairs.
#include <cmath>

#include <gtest/gtest.h>

#include "engine/world.h"

namespace fe = fracmap::engine;

namespace {

fe::Material test_material() {
  fe::Material m;
  m.density = 2000.0;
  m.contact_modulus = 1.0e9;
  m.stiffness_ratio = 2.0;
  m.friction = 0.5;
  m.bond_modulus = 2.0e9;
  m.bond_stiffness_ratio = 4.0;
  m.bond_radius_ratio = 1.0;
  return m;
}

// Two disks of radius r on the x axis, centres at 0 and d, no walls.
void make_pair(fe::World& w, double r, double d) {
  w.particles.add(0.0, 0.0, r);
  w.particles.add(d, 0.0, r);
  w.update_masses();
  w.walls.active = {0, 0, 0, 0};
  w.configure_walls();
}

fe::WorldSettings quiet() {
  fe::WorldSettings s;
  s.damping = 0.0;
  s.fixed_timestep = 1e-8;
  return s;
}

}  // namespace

TEST(ContactLaw, NormalForceIsStiffnessTimesOverlap) {
  fe::ContactLaw law{1.0e6, 0.5e6, 0.5};
  fe::ContactResult r = fe::contact_law(law, 1e-6, 0.0, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(r.fn, 1.0);
  EXPECT_DOUBLE_EQ(r.fs, 0.0);
  fe::ContactResult apart = fe::contact_law(law, -1e-6, 1.0, 5.0, 1e-6);
  EXPECT_EQ(apart.fn, 0.0);
  EXPECT_EQ(apart.fs, 0.0);
}

TEST(ContactLaw, ShearIsIncrementalAndCappedByCoulomb) {
  fe::ContactLaw law{1.0e6, 0.5e6, 0.5};
  // 1 um of relative tangential motion: dFs = -Ks*du = -0.5 N, below the cap 0.5*1 N.
  fe::ContactResult r = fe::contact_law(law, 1e-6, 1.0, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(r.fs, -0.5);
  EXPECT_DOUBLE_EQ(r.slip_work, 0.0);
  // Another 2 um: trial -1.5 N, capped at -0.5 N; slip 2 um at 0.5 N = 1e-6 J.
  fe::ContactResult s = fe::contact_law(law, 1e-6, 2.0, r.fs, 1e-6);
  EXPECT_DOUBLE_EQ(s.fs, -0.5);
  EXPECT_NEAR(s.slip_work, 1e-6, 1e-18);
}

// The cap takes the trial force's sign in both directions (copysign, not a
// test of the sign), and a zero trial stays below any cap.
TEST(ContactLaw, CappedShearKeepsTheSignOfTheTrial) {
  fe::ContactLaw law{1.0e6, 0.5e6, 0.5};
  fe::ContactResult up = fe::contact_law(law, 1e-6, -3.0, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(up.fs, 0.5);
  EXPECT_NEAR(up.slip_work, 0.5 * 1.0 / 0.5e6, 1e-18);
  fe::ContactResult down = fe::contact_law(law, 1e-6, 3.0, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(down.fs, -0.5);
  EXPECT_DOUBLE_EQ(up.slip_work, down.slip_work);
  fe::ContactResult zero = fe::contact_law(law, 1e-6, 0.0, -0.0, 1e-6);
  EXPECT_EQ(zero.fs, 0.0);
  EXPECT_EQ(zero.slip_work, 0.0);
}

TEST(ContactLaw, PairInWorldGivesEqualAndOppositeForces) {
  fe::World w(test_material(), quiet());
  const double r = 1e-3, overlap = 1e-6;
  make_pair(w, r, 2 * r - overlap);
  w.step();
  // K_n = A*E_c/L = (2 r t) E_c / (2 r) = E_c t.
  double kn = 1.0e9;
  EXPECT_NEAR(w.contacts.fn[0], kn * overlap, 1e-9 * kn * overlap);
  EXPECT_NEAR(w.particles.fx[0], -kn * overlap, 1e-6);
  EXPECT_NEAR(w.particles.fx[1], kn * overlap, 1e-6);
  EXPECT_DOUBLE_EQ(w.particles.fx[0] + w.particles.fx[1], 0.0);
  EXPECT_DOUBLE_EQ(w.particles.moment[0], 0.0);
}

TEST(ContactLaw, TangentialSlidingProducesMomentsOfSameSign) {
  fe::World w(test_material(), quiet());
  const double r = 1e-3;
  make_pair(w, r, 2 * r - 1e-6);
  w.particles.fixed = {1, 1};
  w.particles.vy[1] = 1e-3;  // b slides along +y = +t
  w.step();
  double fs = w.contacts.fs[0];
  EXPECT_LT(fs, 0.0);  // resists the sliding
  double ks = 1.0e9 / 2.0;
  EXPECT_NEAR(fs, -ks * 1e-3 * 1e-8, 1e-12);
  // Moment on each disk is -lever*Fs, lever = r - overlap/2.
  EXPECT_NEAR(w.particles.moment[0], -(r - 0.5e-6) * fs, 1e-15);
  EXPECT_NEAR(w.particles.moment[1], -(r - 0.5e-6) * fs, 1e-15);
}

TEST(ParallelBond, TensionBuildsLinearlyAndBreaksTensile) {
  fe::World w(test_material(), quiet());
  const double r = 1e-3;
  make_pair(w, r, 2 * r);
  const double sigma_c = 5e6;
  w.add_bond(0, 1, sigma_c, 1e12);
  w.particles.fixed = {1, 1};
  w.particles.vx[1] = 1e-2;  // pulled apart at 1 cm/s
  // kn_b = E_b/(2r), A = 2 r t: sigma = kn_b * gap = E_b*gap/(2r).
  double gap_at_break = sigma_c * 2 * r / 2.0e9;
  double steps_to_break = gap_at_break / (1e-2 * 1e-8);
  // After 10 steps, Fn = -kn_b*A*gap.
  w.run(10);
  double gap = 10 * 1e-2 * 1e-8;
  double kn_area = 2.0e9 / (2 * r) * 2 * r;
  EXPECT_NEAR(w.bonds.fn[0], -kn_area * gap, 1e-9 * kn_area * gap);
  EXPECT_TRUE(w.cracks.empty());
  w.run(static_cast<std::uint64_t>(steps_to_break * 1.01) - 10);
  ASSERT_EQ(w.cracks.size(), 1u);
  EXPECT_EQ(w.cracks[0].type, fe::CrackType::tensile);
  EXPECT_NEAR(w.cracks[0].time, steps_to_break * 1e-8, 2e-8);
  EXPECT_EQ(w.bonds.intact[0], 0);
  // The crack lies at the contact point, normal to the line of centres.
  EXPECT_NEAR(w.cracks[0].x, r + 0.5 * w.cracks[0].time * 1e-2, 1e-9);
  EXPECT_NEAR(std::fabs(w.cracks[0].angle), M_PI / 2, 1e-12);
}

TEST(ParallelBond, ShearBreaksInShearAtItsStrength) {
  fe::World w(test_material(), quiet());
  const double r = 1e-3;
  make_pair(w, r, 2 * r);
  const double tau_c = 2e6;
  w.add_bond(0, 1, 1e12, tau_c);
  w.particles.fixed = {1, 1};
  w.particles.vy[1] = 1e-2;
  // ks_b = kn_b/4 = E_b/(2r)/4; tau = ks_b*u_s.
  double ks = 2.0e9 / (2 * r) / 4.0;
  double us_at_break = tau_c / ks;
  double steps_to_break = us_at_break / (1e-2 * 1e-8);
  w.run(static_cast<std::uint64_t>(steps_to_break * 0.99));
  EXPECT_TRUE(w.cracks.empty());
  w.run(static_cast<std::uint64_t>(steps_to_break * 0.03));
  ASSERT_EQ(w.cracks.size(), 1u);
  EXPECT_EQ(w.cracks[0].type, fe::CrackType::shear);
}

TEST(ParallelBond, RelativeRotationBuildsMomentAndEdgeStress) {
  fe::World w(test_material(), quiet());
  const double r = 1e-3;
  make_pair(w, r, 2 * r);
  w.add_bond(0, 1, 1e12, 1e12);
  w.particles.fixed = {1, 1};
  w.particles.omega[1] = 1.0;  // b rotates at 1 rad/s
  w.run(100);
  double dtheta = 100 * 1e-8;
  double kn = 2.0e9 / (2 * r);
  double inertia = 2.0 / 3.0 * 1.0 * r * r * r;
  EXPECT_NEAR(w.bonds.m[0], -kn * inertia * dtheta, 1e-9 * kn * inertia * dtheta);
  fe::BondStress s = fe::bond_stress(0.0, 0.0, w.bonds.m[0], r, 1.0);
  EXPECT_NEAR(s.sigma, kn * dtheta * r, 1e-6 * kn * dtheta * r);  // |M| R / I = kn*dtheta*R
}
