// Injection is never lost (the open-fractures issue): in a sealed block
// the borehole keeps its pressure at every sample after breakdown and the
// injected volume equals the stored fluid's change to round-off, while the
// hydraulic fracture grows to the block's edge. Model 5 read exactly 0 MPa
// in 76 of these samples (the borehole's domain written off).
//
// Without the cavitation clamp a fracture opening faster than fluid arrives
// may suck the borehole below zero for a moment (measured: one sample of
// 77 at -0.06 MPa, decision 0015); exactly 0 is what a lost borehole reads,
// so that run is held to "never exactly 0", and the same block with
// `fluid.cavitation = true` to "always above 0".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/genesis.h"
#include "engine/simulation.h"
#include "studies/scene_file.h"

namespace fracmap {
namespace {

void check_sealed_run(bool cavitation) {
  engine::Scene scene = study::load_scene_file(FRACMAP_SEALED_SCENE);
  ASSERT_FALSE(scene.fluid.drained_boundary);
  scene.fluid.cavitation = cavitation;
  engine::Specimen specimen = engine::make_specimen(scene.material, scene.specimen, {});
  engine::SimulationResult r = engine::simulate(scene, specimen);
  ASSERT_EQ(r.status, engine::RunStatus::ok) << r.reason;
  // The fracture reaches the edge: a crack within three mean diameters of it.
  const double half = 0.5 * scene.specimen.width;
  double reach = 0.0;
  for (const engine::Crack& c : r.cracks) {
    reach = std::max({reach, std::fabs(c.x - half), std::fabs(c.y - half)});
  }
  std::printf("cavitation %d: cracks %zu, farthest %.1f mm of %.1f, mass balance %.2e, rebuilds %llu\n",
              cavitation ? 1 : 0, r.cracks.size(), reach * 1e3, half * 1e3, r.mass_balance_error,
              static_cast<unsigned long long>(r.fluid_rebuilds));
  EXPECT_GT(reach, half - 3.0 * r.particle_diameter);
  // From the pressure peak (breakdown) on.
  ASSERT_GT(r.breakdown_pressure, 0.0);
  std::size_t peak = 0;
  for (std::size_t k = 0; k < r.timeseries.size(); ++k) {
    if (r.timeseries[k].injection_pressure > r.timeseries[peak].injection_pressure) peak = k;
  }
  double lowest = r.timeseries[peak].injection_pressure;
  for (std::size_t k = peak; k < r.timeseries.size(); ++k) {
    const double p = r.timeseries[k].injection_pressure;
    lowest = std::min(lowest, p);
    if (cavitation) {
      EXPECT_GT(p, 0.0) << "sample " << k << " at " << r.timeseries[k].time << " s";
    } else {
      EXPECT_NE(p, 0.0) << "sample " << k << " at " << r.timeseries[k].time << " s";
    }
  }
  std::printf("lowest borehole pressure after the peak %.3f MPa\n", lowest / 1e6);
  EXPECT_LT(r.mass_balance_error, 1e-9);
  // All of it went in (the run ends within one step of the duration).
  EXPECT_NEAR(r.injected_volume, scene.injection.rate * scene.injection.duration,
              1e-3 * r.injected_volume);
}

TEST(SealedInjection, BoreholeIsNeverLostWhileTheFractureReachesTheEdge) { check_sealed_run(false); }

TEST(SealedInjection, BoreholeKeepsAPositivePressureWithCavitation) { check_sealed_run(true); }

}  // namespace
}  // namespace fracmap
