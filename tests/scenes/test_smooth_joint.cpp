// The smooth joint in a coupled run (decision 0043): the tiny laboratory
// scene with its band's centre line a smooth joint runs to its end, gives
// the same bits at one and two threads, and is not the run without it.
#include <gtest/gtest.h>

#include <cstring>

#include "engine/genesis.h"
#include "engine/simulation.h"
#include "studies/scene_file.h"

namespace fracmap {
namespace {

bool same_cracks(const std::vector<engine::Crack>& a, const std::vector<engine::Crack>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::memcmp(&a[k].time, &b[k].time, sizeof(double)) != 0 || a[k].bond != b[k].bond ||
        a[k].type != b[k].type || std::memcmp(&a[k].angle, &b[k].angle, sizeof(double)) != 0) {
      return false;
    }
  }
  return true;
}

TEST(SmoothJointScene, SameBitsAtOneAndTwoThreadsAndNotTheRunWithoutIt) {
  engine::Scene plain = study::load_scene_file(FRACMAP_TINY_LAB_SCENE);
  ASSERT_EQ(plain.prefractures.size(), 1u);
  const engine::Specimen specimen = engine::make_specimen(plain.material, plain.specimen, {});
  engine::Scene joint = plain;
  joint.prefractures[0].smooth_joint = true;
  joint.numerics.threads = 1;
  const engine::SimulationResult one = engine::simulate(joint, specimen);
  joint.numerics.threads = 2;
  const engine::SimulationResult two = engine::simulate(joint, specimen);
  ASSERT_EQ(one.status, engine::RunStatus::ok) << one.reason;
  ASSERT_EQ(two.status, engine::RunStatus::ok) << two.reason;
  EXPECT_GT(one.cracks.size(), 10u);
  EXPECT_TRUE(same_cracks(one.cracks, two.cracks));
  EXPECT_EQ(std::memcmp(&one.breakdown_pressure, &two.breakdown_pressure, sizeof(double)), 0);
  const engine::SimulationResult off = engine::simulate(plain, specimen);
  ASSERT_EQ(off.status, engine::RunStatus::ok) << off.reason;
  EXPECT_FALSE(same_cracks(off.cracks, one.cracks)) << "the joint must change the run";
}

}  // namespace
}  // namespace fracmap
