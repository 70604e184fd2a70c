// Smooth joints (engine/joints.h, decision 0043): a pair straddling the
// joint is pressed along the joint's normal and slides along it.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "engine/joints.h"
#include "engine/simulation.h"
#include "engine/world.h"
#include "tests/engine/pair_material.h"

namespace fe = fracmap::engine;

namespace {

constexpr double kR = 1e-3;

fe::Material material() { return fe::testing::pair_material(); }

// Two disks across the line y = 0, their line of centres `tilt` from the
// joint's normal, overlapping by 1 % of a radius; both move as prescribed.
void straddling_pair(fe::World& w, double tilt) {
  const double d = 1.98 * kR;
  w.particles.add(0.0, -0.5 * d * std::cos(tilt), kR);
  w.particles.add(d * std::sin(tilt), 0.5 * d * std::cos(tilt), kR);
  w.update_masses();
  w.walls.active = {0, 0, 0, 0};
  w.configure_walls();
  w.particles.fixed[0] = 1;
  w.particles.fixed[1] = 1;
}

fe::Joint horizontal_joint() { return {0.0, 0.0, 1.0, 0.0, 1.0}; }

}  // namespace

TEST(SmoothJoint, TheCodeNamesTheJointAndTheSideOfB) {
  const std::vector<fe::Joint> joints{horizontal_joint()};
  EXPECT_EQ(fe::joint_code(joints, 0.0, -1e-3, 0.5e-3, 1e-3), 1);  // b above: normal's side
  EXPECT_EQ(fe::joint_code(joints, 0.0, 1e-3, 0.5e-3, -1e-3), 0);
  EXPECT_EQ(fe::joint_code(joints, 0.0, 1e-3, 0.5e-3, 2e-3), -1);  // same side
  EXPECT_EQ(fe::joint_code(joints, 2.0, -1e-3, 2.0, 1e-3), -1);    // beyond its length
  const fe::JointFrame f = fe::joint_frame(joints, 1);
  EXPECT_DOUBLE_EQ(f.nx, 0.0);
  EXPECT_DOUBLE_EQ(f.ny, 1.0);  // from a (below) to b (above)
}

// Sliding b along the joint: the ordinary contact's normal force follows the
// disks' overlap, which the slide changes; the joint's stays what it was.
TEST(SmoothJoint, SlidingAlongTheJointDoesNotPressThePair) {
  const double tilt = 0.6;  // rad between the line of centres and the joint normal
  fe::WorldSettings s;
  s.damping = 0.0;
  fe::World plain(material(), s), jointed(material(), s);
  straddling_pair(plain, tilt);
  straddling_pair(jointed, tilt);
  jointed.set_joints({horizontal_joint()});
  plain.step();
  jointed.step();
  ASSERT_EQ(jointed.contacts.size(), 1u);
  ASSERT_EQ(jointed.contacts.joint[0], 1);
  const double fn0 = jointed.contacts.fn[0];
  // The joint takes the contact's force along its own normal.
  EXPECT_NEAR(fn0, plain.contacts.fn[0] * std::cos(tilt), 1e-9 * plain.contacts.fn[0]);
  const double plain_fn0 = plain.contacts.fn[0];
  // b slides back along -x, towards riding over a, by 2.5 % of a radius.
  for (fe::World* w : {&plain, &jointed}) w->particles.vx[1] = -1e-3;
  const int steps = static_cast<int>(25e-6 / 1e-3 / jointed.dt);
  for (int k = 0; k < steps; ++k) {
    plain.step();
    jointed.step();
  }
  ASSERT_TRUE(jointed.health.ok());
  EXPECT_GT(plain.contacts.fn[0], 1.5 * plain_fn0)
      << "the plain contact is pressed harder as the disks ride into each other";
  EXPECT_NEAR(jointed.contacts.fn[0], fn0, 1e-9 * fn0);
  // The joint's shear force is capped by friction, along the joint.
  EXPECT_NEAR(std::fabs(jointed.contacts.fs[0]), 0.5 * fn0, 1e-9 * fn0);
  EXPECT_NEAR(std::fabs(jointed.contacts.load[0].fx), 0.5 * fn0, 1e-9 * fn0);
  EXPECT_NEAR(jointed.contacts.load[0].fy, fn0, 1e-9 * fn0);
  EXPECT_GT(jointed.energy.friction, 0.0);
}

// The joint takes over a loaded pair with the same force on each disk.
TEST(SmoothJoint, TakingOverAPairKeepsItsForce) {
  const double tilt = 0.3;  // tan 0.3 < mu: the pair's force is inside the friction cone
  fe::WorldSettings s;
  s.damping = 0.0;
  fe::World w(material(), s);
  straddling_pair(w, tilt);
  w.step();
  const fe::SlotLoad before = w.contacts.load[0];
  w.set_joints({horizontal_joint()});
  w.step();
  const fe::SlotLoad after = w.contacts.load[0];
  const double scale = std::hypot(before.fx, before.fy);
  ASSERT_GT(scale, 0.0);
  EXPECT_NEAR(after.fx, before.fx, 1e-9 * scale);
  EXPECT_NEAR(after.fy, before.fy, 1e-9 * scale);
  EXPECT_NEAR(after.m[0], before.m[0], 1e-9 * scale * kR);
}

// A bonded joint pulled apart along its normal breaks in tension, as a
// crack along the joint, once -F_n / A reaches the bond's tensile strength.
TEST(SmoothJoint, ABondedJointBreaksInTensionAlongIt) {
  const double tilt = 0.5;
  fe::WorldSettings s;
  s.damping = 0.0;
  fe::World w(material(), s);
  straddling_pair(w, tilt);
  const double sigma_c = 1e6, tau_c = 1e9;
  w.add_bond(0, 1, sigma_c, tau_c);
  w.set_joints({horizontal_joint()});
  w.step();
  ASSERT_EQ(w.contacts.joint[0], 1);
  w.particles.vy[1] = 1e-2;  // b leaves along the joint normal
  double peak = 0.0;
  for (int k = 0; k < 200000 && w.cracks.empty(); ++k) {
    w.step();
    if (w.bonds.intact[0]) peak = std::max(peak, -w.bonds.fn[0] / w.bonds.area[0]);
  }
  ASSERT_EQ(w.cracks.size(), 1u);
  EXPECT_EQ(w.cracks[0].type, fe::CrackType::tensile);
  EXPECT_NEAR(w.cracks[0].angle, 0.0, 1e-12);  // along the joint, not across the line of centres
  EXPECT_GT(peak, 0.9 * sigma_c);
  EXPECT_LE(peak, sigma_c);
  EXPECT_DOUBLE_EQ(w.bonds.m[0], 0.0);  // a joint carries no moment
}

// Without joints nothing reads the joint arrays.
TEST(SmoothJoint, AWorldWithoutJointsKeepsNoJointState) {
  fe::World w(material(), fe::WorldSettings{});
  straddling_pair(w, 0.2);
  w.step();
  EXPECT_TRUE(w.contacts.joint.empty());
  EXPECT_TRUE(w.contacts.un.empty());
}

// The scene's joint is the band's centre line; a cohesionless one starts
// without its own pairs' bonds, and the band's other bonds keep theirs.
TEST(SmoothJoint, TheSceneInstallsTheBandsCentreLine) {
  for (bool cohesionless : {false, true}) {
    fe::World w(material(), fe::WorldSettings{});
    // A band at theta 90 through x = 40 mm: one pair across its centre
    // line, one inside the band on one side of it.
    w.particles.add(39e-3, 0.0, kR);
    w.particles.add(41e-3, 0.0, kR);
    w.particles.add(38.5e-3, 5e-3, kR);
    w.particles.add(38.5e-3, 7e-3, kR);
    w.update_masses();
    w.add_bond(0, 1, 1e6, 1e6);
    w.add_bond(2, 3, 1e6, 1e6);
    fe::Scene scene;
    fe::PreFracture pf;
    pf.theta = 1.5707963267948966;
    pf.distance = 40e-3;
    pf.half_length = 20e-3;
    pf.smooth_joint = true;
    pf.joint_cohesionless = cohesionless;
    scene.prefractures = {pf};
    fe::install_smooth_joints(w, scene, 0.0, 0.0);
    ASSERT_EQ(w.joints().size(), 1u);
    EXPECT_NEAR(w.joints()[0].ox, 40e-3, 1e-15);
    EXPECT_EQ(w.bonds.intact[0], cohesionless ? 0 : 1) << cohesionless;
    EXPECT_EQ(w.bonds.intact[1], 1) << cohesionless;
    EXPECT_TRUE(w.cracks.empty());
    w.step();
    ASSERT_FALSE(w.contacts.joint.empty());
    EXPECT_GE(w.contacts.joint[0], 0);  // pair (0, 1)
  }
}
