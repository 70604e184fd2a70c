// The fluid that leaked through the fault (engine/field_metrics.h,
// docs/decisions/0026): each region's gain is what its pores hold at the end
// less what they held at the start, whatever the pores are (a rebuilt
// network has other pores), in the fault's own frame at any angle; and a
// run's field figures carry it.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "engine/field_metrics.h"
#include "engine/prefracture.h"

namespace fe = fracmap::engine;

namespace {

// A fault at theta, its centre distance L_d along +x from the borehole at
// (bx, by): L_h 5 m, L_t 2 m.
fe::PreFracture fault(double theta_deg, double distance) {
  fe::PreFracture f;
  f.theta = theta_deg * std::numbers::pi / 180.0;
  f.distance = distance;
  f.half_length = 5.0;
  f.thickness = 2.0;
  return f;
}

// A pore at (along, across) in the fault's frame, holding `fluid`.
fe::PressureSample pore(const fe::PreFracture& f, double bx, double by, double along, double across,
                        double fluid) {
  const double ux = std::cos(f.theta), uy = std::sin(f.theta);
  fe::PressureSample p;
  p.x = bx + f.distance + along * ux - across * uy;
  p.y = by + along * uy + across * ux;
  p.volume = fluid;
  p.fluid = fluid;
  return p;
}

}  // namespace

TEST(FieldLeakage, EachRegionGainsWhatItsPoresGainedAtAnyAngle) {
  for (double theta : {90.0, 60.0, 30.0}) {
    const double bx = 250.0, by = 240.0;
    const fe::PreFracture f = fault(theta, 10.0);
    // The borehole's side of the band: the sign of its across coordinate.
    const double side = fe::band_point(f, bx, by, bx, by).across > 0.0 ? 1.0 : -1.0;
    std::vector<fe::PressureSample> start, end;
    // In the band: 2.0 at the start, 2.3 at the end in three pores (a rebuild split it).
    start.push_back(pore(f, bx, by, 1.0, 0.2, 2.0));
    end.push_back(pore(f, bx, by, 0.5, 0.3, 1.0));
    end.push_back(pore(f, bx, by, 1.5, -0.4, 0.8));
    end.push_back(pore(f, bx, by, -4.0, 0.9, 0.5));
    // Past the band, away from the borehole: 1.0 -> 1.25, part of it off the
    // band's length (the band's line extended).
    start.push_back(pore(f, bx, by, 0.0, -side * 3.0, 1.0));
    end.push_back(pore(f, bx, by, 0.0, -side * 3.0, 1.1));
    end.push_back(pore(f, bx, by, 8.0, -side * 1.5, 0.15));
    // The borehole's side and off the band's ends: 5.0 -> 6.0, not leaked.
    start.push_back(pore(f, bx, by, 0.0, side * 4.0, 5.0));
    end.push_back(pore(f, bx, by, 0.0, side * 4.0, 5.5));
    end.push_back(pore(f, bx, by, 6.0, 0.0, 0.5));
    const fe::FaultLeakage l = fe::fault_leakage(f, bx, by, start, end, 1.55);
    EXPECT_NEAR(l.fault_fluid, 0.3, 1e-12) << theta;
    EXPECT_NEAR(l.beyond_fluid, 0.25, 1e-12) << theta;
    EXPECT_NEAR(l.leaked_fluid, 0.55, 1e-12) << theta;
    EXPECT_NEAR(l.leaked_share, 0.55 / 1.55, 1e-12) << theta;
  }
}

TEST(FieldLeakage, FluidMovedWithinTheFaultIsNoLeak) {
  const fe::PreFracture f = fault(60.0, 10.0);
  std::vector<fe::PressureSample> start = {pore(f, 0, 0, -3.0, 0.0, 1.0), pore(f, 0, 0, 3.0, 0.0, 1.0)};
  std::vector<fe::PressureSample> end = {pore(f, 0, 0, -3.0, 0.0, 0.4), pore(f, 0, 0, 3.0, 0.0, 1.6)};
  const fe::FaultLeakage l = fe::fault_leakage(f, 0.0, 0.0, start, end, 0.0);
  EXPECT_NEAR(l.fault_fluid, 0.0, 1e-15);
  EXPECT_EQ(l.beyond_fluid, 0.0);
  EXPECT_EQ(l.leaked_share, 0.0);  // nothing injected: no share
}

TEST(FieldLeakage, ARunsFieldFiguresCarryItOnlyWithBothFields) {
  fe::Scene scene;
  scene.prefractures = {fault(90.0, 10.0)};
  fe::SimulationResult r;
  r.injected_volume = 2.0;
  r.final_pressure = {pore(scene.prefractures[0], 0, 0, 0.0, 0.0, 1.5)};
  // Without the start's field nothing is claimed.
  EXPECT_EQ(fe::field_metrics(scene, r, 0.0, 0.0).leakage.leaked_fluid, 0.0);
  r.initial_pressure = {pore(scene.prefractures[0], 0, 0, 0.0, 0.0, 1.0)};
  const fe::FieldMetrics m = fe::field_metrics(scene, r, 0.0, 0.0);
  EXPECT_NEAR(m.leakage.fault_fluid, 0.5, 1e-15);
  EXPECT_NEAR(m.leakage.leaked_share, 0.25, 1e-15);
  // Without a pre-fracture there is no fault to leak through.
  scene.prefractures.clear();
  EXPECT_EQ(fe::field_metrics(scene, r, 0.0, 0.0).leakage.leaked_fluid, 0.0);
}
