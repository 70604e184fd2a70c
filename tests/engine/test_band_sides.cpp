// The band's two sides (engine/band_sides.h): the disks just outside the band
// per length bin, and their relative motion, which is the band's slip along
// it and its opening across it (issue 18).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/band_sides.h"
#include "engine/prefracture.h"

namespace fe = fracmap::engine;

namespace {

constexpr double kMm = 1e-3;
constexpr double kPi = 3.141592653589793;

// A band at 30 deg, 5 mm thick, 20 mm half-length, centred 40 mm along +x
// of the origin; disks (1 mm radius) on a 2 mm grid around it.
struct Scene {
  fe::PreFracture pf;
  fe::Particles p;
  double d = 2 * kMm;
};

Scene grid() {
  Scene s;
  s.pf.theta = kPi / 6.0;
  s.pf.distance = 40 * kMm;
  s.pf.half_length = 20 * kMm;
  s.pf.thickness = 5 * kMm;
  for (double x = 10; x <= 70; x += 2) {
    for (double y = -30; y <= 30; y += 2) s.p.add(x * kMm, y * kMm, 1 * kMm);
  }
  return s;
}

// Moves every disk on the band's +across side (beyond the band) by (along, across) m.
void move_upper(Scene& s, double along, double across) {
  const double ux = std::cos(s.pf.theta), uy = std::sin(s.pf.theta);
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    const fe::BandPoint b = fe::band_point(s.pf, 0.0, 0.0, s.p.x[i], s.p.y[i]);
    if (b.across <= 0.5 * s.pf.thickness) continue;
    s.p.x[i] += along * ux - across * uy;
    s.p.y[i] += along * uy + across * ux;
  }
}

}  // namespace

TEST(BandSides, EachBinHasDisksOnBothSidesOutsideTheBand) {
  Scene s = grid();
  const fe::ClassifyThresholds th;
  const fe::BandSides sides = fe::choose_band_sides(s.p, s.pf, 0.0, 0.0, s.d, th);
  // 40 mm of band in bins of 2 d = 4 mm.
  ASSERT_EQ(sides.upper.size(), 10u);
  ASSERT_EQ(sides.lower.size(), 10u);
  const double inner = 0.5 * s.pf.thickness + th.band_margin_diameters * s.d;
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_FALSE(sides.upper[k].empty()) << k;
    EXPECT_FALSE(sides.lower[k].empty()) << k;
    for (std::uint32_t i : sides.upper[k]) {
      const fe::BandPoint b = fe::band_point(s.pf, 0.0, 0.0, s.p.x[i], s.p.y[i]);
      EXPECT_GT(b.across, inner);
      EXPECT_LT(b.across, inner + fe::kSideDepthDiameters * s.d);
    }
    for (std::uint32_t i : sides.lower[k]) {
      EXPECT_LT(fe::band_point(s.pf, 0.0, 0.0, s.p.x[i], s.p.y[i]).across, -inner);
    }
  }
  std::vector<double> slip, opening;
  fe::band_motion(sides, s.p, s.pf, slip, opening);
  for (std::size_t k = 0; k < 10; ++k) {
    EXPECT_EQ(slip[k], 0.0);
    EXPECT_EQ(opening[k], 0.0);
  }
}

TEST(BandSides, SlipAlongAndOpeningAcrossAreTheUpperSidesMotion) {
  Scene s = grid();
  const fe::BandSides sides = fe::choose_band_sides(s.p, s.pf, 0.0, 0.0, s.d, {});
  std::vector<double> slip, opening;
  move_upper(s, 30e-6, 0.0);  // 30 um along the band
  fe::band_motion(sides, s.p, s.pf, slip, opening);
  for (std::size_t k = 0; k < slip.size(); ++k) {
    EXPECT_NEAR(slip[k], 30e-6, 1e-12) << k;
    EXPECT_NEAR(opening[k], 0.0, 1e-12) << k;
  }
  move_upper(s, 0.0, 12e-6);  // and 12 um apart
  fe::band_motion(sides, s.p, s.pf, slip, opening);
  for (std::size_t k = 0; k < slip.size(); ++k) {
    EXPECT_NEAR(slip[k], 30e-6, 1e-12) << k;
    EXPECT_NEAR(opening[k], 12e-6, 1e-12) << k;
  }
  // The whole block moved rigidly: no relative motion.
  for (std::size_t i = 0; i < s.p.size(); ++i) {
    s.p.x[i] += 1e-3;
    s.p.y[i] -= 2e-3;
  }
  fe::band_motion(sides, s.p, s.pf, slip, opening);
  EXPECT_NEAR(slip[3], 30e-6, 1e-12);
  EXPECT_NEAR(opening[3], 12e-6, 1e-12);
}
