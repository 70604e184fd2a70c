// Injection is never lost (the open-fractures issue): in a sealed block
// the borehole keeps a positive pressure at every sample after breakdown
// and the injected volume equals the stored fluid's change to round-off,
// while the hydraulic fracture grows to the block's edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/genesis.h"
#include "engine/simulation.h"
#include "studies/scene_file.h"

namespace fracmap {
namespace {

TEST(SealedInjection, BoreholeKeepsItsPressureWhileTheFractureReachesTheEdge) {
  engine::Scene scene = study::load_scene_file(FRACMAP_SEALED_SCENE);
  ASSERT_FALSE(scene.fluid.drained_boundary);
  engine::Specimen specimen = engine::make_specimen(scene.material, scene.specimen, {});
  engine::SimulationResult r = engine::simulate(scene, specimen);
  ASSERT_EQ(r.status, engine::RunStatus::ok) << r.reason;
  // The fracture reaches the edge: a crack within three mean diameters of it.
  const double half = 0.5 * scene.specimen.width;
  double reach = 0.0;
  for (const engine::Crack& c : r.cracks) {
    reach = std::max({reach, std::fabs(c.x - half), std::fabs(c.y - half)});
  }
  std::printf("cracks %zu, farthest %.1f mm of %.1f, mass balance %.2e, rebuilds %llu\n",
              r.cracks.size(), reach * 1e3, half * 1e3, r.mass_balance_error,
              static_cast<unsigned long long>(r.fluid_rebuilds));
  EXPECT_GT(reach, half - 3.0 * r.particle_diameter);
  // Breakdown: the first sample after the pressure peak with new cracks.
  ASSERT_GT(r.breakdown_pressure, 0.0);
  std::size_t peak = 0;
  for (std::size_t k = 0; k < r.timeseries.size(); ++k) {
    if (r.timeseries[k].injection_pressure > r.timeseries[peak].injection_pressure) peak = k;
  }
  for (std::size_t k = peak; k < r.timeseries.size(); ++k) {
    EXPECT_GT(r.timeseries[k].injection_pressure, 0.0) << "sample " << k << " at "
                                                        << r.timeseries[k].time << " s";
  }
  EXPECT_LT(r.mass_balance_error, 1e-9);
  // All of it went in (the run ends within one step of the duration).
  EXPECT_NEAR(r.injected_volume, scene.injection.rate * scene.injection.duration,
              1e-3 * r.injected_volume);
}

}  // namespace
}  // namespace fracmap
