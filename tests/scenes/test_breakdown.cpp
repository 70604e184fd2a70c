// Breakdown against Hubbert-Willis (PHYSICS.md 6): with a fluid that cannot
// enter the rock, the borehole breaks down near p_b = 3 sigma_h - sigma_H +
// T0. T0 comes from the direct tension test on the run's own specimen (the
// same packing, without the hole), so nothing is fitted to the run.
//
// The bonded-particle hole breaks down above Hubbert-Willis when it is only a
// few grains across: the hoop stress falls steeply over the first grain, and
// the crack must then grow against the model's toughness. The scene's hole is
// ~22 mean grain diameters across, at the paper resolution. Measured: +22 %
// at (10, 5) and +8 % at (8, 5) MPa. Coarser levels stay further off: the
// standard level with a 30 mm hole reads +40 / +26 % (docs/fidelity.md has
// the series).
#include <gtest/gtest.h>

#include <cstdio>
#include <utility>

#include "engine/genesis.h"
#include "engine/labtest.h"
#include "engine/simulation.h"
#include "studies/scene_file.h"

namespace fracmap {
namespace {

TEST(Breakdown, NonPenetratingFluidBreaksDownNearHubbertWillis) {
  engine::Scene scene = study::load_scene_file(FRACMAP_BREAKDOWN_SCENE);
  ASSERT_TRUE(scene.prefractures.empty());
  engine::Specimen specimen = engine::make_specimen(scene.material, scene.specimen, {});
  engine::TensileResult tension = engine::direct_tension_test(specimen, engine::LabOptions{});
  ASSERT_EQ(tension.status, engine::RunStatus::ok);
  const double t0 = tension.tensile_strength;
  std::printf("particles %zu, T0 %.3f MPa\n", specimen.particle_count(), t0 / 1e6);
  for (auto [sigma_H, sigma_h] : {std::pair{10e6, 5e6}, std::pair{8e6, 5e6}}) {
    scene.sigma_H = sigma_H;
    scene.sigma_h = sigma_h;
    engine::SimulationResult r = engine::simulate(scene, specimen);
    ASSERT_EQ(r.status, engine::RunStatus::ok) << r.reason;
    const double hw = 3.0 * sigma_h - sigma_H + t0;
    std::printf("(%.0f, %.0f) MPa: breakdown %.3f MPa, Hubbert-Willis %.3f MPa (%+.1f %%)\n",
                sigma_H / 1e6, sigma_h / 1e6, r.breakdown_pressure / 1e6, hw / 1e6,
                100.0 * (r.breakdown_pressure / hw - 1.0));
    EXPECT_GT(r.cracks.size(), 0u) << "the hole must break down";
    EXPECT_NEAR(r.breakdown_pressure / hw, 1.0, 0.25);
  }
}

}  // namespace
}  // namespace fracmap
