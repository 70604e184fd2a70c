// Interaction classification (PHYSICS.md 4) on hand-built crack and
// pressure fields: every class and subtype, the metrics behind them, and a
// reclassification of the same fields with other thresholds.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "engine/classify.h"

namespace fe = fracmap::engine;

namespace {

constexpr double kMm = 1e-3;
constexpr double kPi = 3.141592653589793;

// Borehole at the origin (r 5 mm), grains 2 mm, a vertical pre-fracture
// 5 mm thick centred 40 mm along +x, 40 mm half-length; (13, 3) MPa.
fe::ClassifyInput base(double theta = 0.5 * kPi) {
  fe::ClassifyInput in;
  in.borehole_radius = 5 * kMm;
  in.prefracture.theta = theta;
  in.prefracture.distance = 40 * kMm;
  in.prefracture.half_length = 40 * kMm;
  in.prefracture.thickness = 5 * kMm;
  in.sigma_H = 13e6;
  in.sigma_h = 3e6;
  in.particle_diameter = 2 * kMm;
  in.injection_start = 0.0;
  return in;
}

// Cracks every 1 mm from (x0, y0) to (x1, y1) (mm), times t0, t0 + dt, ...
void line(fe::ClassifyInput& in, double x0, double y0, double x1, double y1, double t0,
          fe::CrackType type = fe::CrackType::tensile, bool in_band = false, double dt = 1e-3) {
  double len = std::hypot(x1 - x0, y1 - y0);
  int n = static_cast<int>(std::floor(len)) + 1;
  for (int k = 0; k < n; ++k) {
    double f = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
    fe::Crack c{};
    c.time = t0 + dt * k;
    c.x = (x0 + f * (x1 - x0)) * kMm;
    c.y = (y0 + f * (y1 - y0)) * kMm;
    c.size = 2 * kMm;
    c.type = type;
    c.in_band = in_band ? 1 : 0;
    in.cracks.push_back(c);
  }
}

// The hydraulic fracture from the borehole wall along +x to x_end (mm).
void hydraulic(fe::ClassifyInput& in, double x_end) { line(in, 5.5, 0.0, x_end, 0.0, 0.0); }

// Pressure samples along the band mid-line of the vertical pre-fracture.
void band_pressure(fe::ClassifyInput& in, double y0, double y1, double p) {
  for (double y = y0; y <= y1 + 1e-9; y += 1.0) in.pressure.push_back({40 * kMm, y * kMm, p, 1e-7});
}

}  // namespace

TEST(Classify, NotReachedWhenTheFractureStopsShort) {
  fe::ClassifyInput in = base();
  hydraulic(in, 20.0);
  line(in, 39.5, -20.0, 39.5, 20.0, 0.0, fe::CrackType::shear, true);  // slip of the band by itself, not touched
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::not_reached);
  EXPECT_EQ(o.subtype, fe::CrossSubtype::none);
  EXPECT_FALSE(o.metrics.reached);
  EXPECT_FALSE(o.metrics.time_reached.has_value());
  EXPECT_EQ(o.metrics.band_shear, 41u);
  EXPECT_EQ(o.metrics.hydraulic_cracks, 15u);
  EXPECT_NEAR(o.metrics.normal_stress, 13e6, 1e-6);
  EXPECT_EQ(fe::to_string(o.cls), "not_reached");
}

TEST(Classify, ArrestWhenReachedWithoutCrossingOrDilation) {
  fe::ClassifyInput in = base();
  hydraulic(in, 37.0);
  line(in, 40.0, -6.0, 40.0, 6.0, 0.04, fe::CrackType::shear, true);
  band_pressure(in, -3.0, 3.0, 14e6);  // pressurised only near the arrival point
  band_pressure(in, 4.0, 40.0, 5e6);
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::arrest);
  EXPECT_TRUE(o.metrics.reached);
  ASSERT_TRUE(o.metrics.time_reached.has_value());
  // The first HF crack within 3 d = 6 mm of the near edge (x >= 31.5 mm): crack 26 at 31.9 mm.
  EXPECT_NEAR(*o.metrics.time_reached, 0.026, 1e-9);
  EXPECT_NEAR(*o.metrics.arrival_along, 0.0, 1e-12);
  EXPECT_EQ(o.metrics.band_shear, 13u);
  EXPECT_EQ(o.metrics.band_tensile, 0u);
  EXPECT_NEAR(o.metrics.band_shear_length, 13 * 2 * kMm, 1e-12);
  EXPECT_EQ(o.metrics.far_cracks, 0u);
  EXPECT_EQ(o.metrics.strands, 0u);
  EXPECT_GT(o.metrics.pressurised_fraction, 0.0);
  EXPECT_LT(o.metrics.pressurised_fraction, 0.2);
  EXPECT_NEAR(o.metrics.fluid_volume, 44 * 1e-7, 1e-15);
  EXPECT_DOUBLE_EQ(o.metrics.max_band_pressure, 14e6);
  EXPECT_FALSE(o.metrics.slip.has_value());
}

TEST(Classify, DilateWhenFluidOpensTheBand) {
  fe::ClassifyInput in = base();
  hydraulic(in, 37.0);
  line(in, 40.0, -30.0, 40.0, 30.0, 0.04, fe::CrackType::tensile, true);
  band_pressure(in, -40.0, 40.0, 15e6);  // above sigma_n = 13 MPa all along
  in.slip = 1e-5;
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::dilate);
  EXPECT_EQ(o.subtype, fe::CrossSubtype::none);
  EXPECT_NEAR(o.metrics.pressurised_fraction, 1.0, 1e-12);
  EXPECT_EQ(o.metrics.band_tensile, 61u);
  ASSERT_TRUE(o.metrics.slip.has_value());
  EXPECT_DOUBLE_EQ(*o.metrics.slip, 1e-5);
  // Pressure below sigma_n (13 MPa) on the same cracks: no dilation.
  for (fe::PressureSample& s : in.pressure) s.pressure = 12e6;
  EXPECT_EQ(fe::classify(in).cls, fe::InteractionClass::arrest);
}

TEST(Classify, DilationIsJudgedOnTheMostPressurisedField) {
  // The band was above sigma_n = 13 MPa all along at 0.05 s, and half of
  // it at 0.03 s; by the end the fracture has drained it to 12 MPa.
  fe::ClassifyInput in = base();
  hydraulic(in, 37.0);
  line(in, 40.0, -30.0, 40.0, 30.0, 0.04, fe::CrackType::tensile, true);
  band_pressure(in, -40.0, 40.0, 12e6);
  in.final_time = 0.1;
  fe::PressureField full, half;
  full.time = 0.05;
  half.time = 0.03;
  for (double y = -40.0; y <= 40.0 + 1e-9; y += 1.0) {
    full.samples.push_back({40 * kMm, y * kMm, 15e6, 1e-7});
    half.samples.push_back({40 * kMm, y * kMm, y < 0.0 ? 16e6 : 12e6, 1e-7});
  }
  in.fields_during = {full, half};
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::dilate);
  EXPECT_NEAR(o.metrics.pressurised_fraction, 1.0, 1e-12);
  ASSERT_TRUE(o.metrics.pressurised_time.has_value());
  EXPECT_DOUBLE_EQ(*o.metrics.pressurised_time, 0.05);
  EXPECT_EQ(o.metrics.final_pressurised_fraction, 0.0);
  EXPECT_DOUBLE_EQ(o.metrics.max_band_pressure, 16e6);
  EXPECT_NEAR(o.metrics.fluid_volume, 81 * 1e-7, 1e-15);  // the final field's
  // Only the half-pressurised field: 50 % is the default threshold, met.
  in.fields_during = {half};
  o = fe::classify(in);
  EXPECT_NEAR(o.metrics.pressurised_fraction, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(*o.metrics.pressurised_time, 0.03);
  EXPECT_EQ(o.cls, fe::InteractionClass::dilate);
  // band_pressure() is the measure on one field.
  fe::BandPressure b = fe::band_pressure(full.samples, in.prefracture, 0.0, 0.0, 13e6, 2 * kMm, {});
  EXPECT_NEAR(b.pressurised_fraction, 1.0, 1e-12);
  // No field above sigma_n: no time, arrest.
  in.fields_during.clear();
  o = fe::classify(in);
  EXPECT_EQ(o.metrics.pressurised_fraction, 0.0);
  EXPECT_FALSE(o.metrics.pressurised_time.has_value());
  EXPECT_EQ(o.cls, fe::InteractionClass::arrest);
}

TEST(Classify, CrossSingleStraightThrough) {
  fe::ClassifyInput in = base();
  hydraulic(in, 37.0);
  line(in, 38.0, 0.0, 42.0, 0.0, 0.04, fe::CrackType::tensile, true);
  line(in, 43.0, 0.0, 70.0, 0.0, 0.05);
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::cross);
  EXPECT_EQ(o.subtype, fe::CrossSubtype::single);
  EXPECT_EQ(o.metrics.strands, 1u);
  EXPECT_EQ(o.metrics.far_cracks, 28u);
  EXPECT_EQ(o.metrics.crossing_cracks, 28u);
  EXPECT_NEAR(o.metrics.far_reach, 27.5 * kMm, 1e-12);
  ASSERT_TRUE(o.metrics.offset.has_value());
  EXPECT_NEAR(*o.metrics.offset, 0.0, 1e-12);
  EXPECT_EQ(fe::to_string(o.subtype), "single");
}

TEST(Classify, CrossMultipleStrands) {
  fe::ClassifyInput in = base();
  hydraulic(in, 37.0);
  line(in, 40.0, -12.0, 40.0, 12.0, 0.04, fe::CrackType::tensile, true);
  line(in, 43.0, -12.0, 70.0, -12.0, 0.07);
  line(in, 43.0, 12.0, 70.0, 12.0, 0.07);
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::cross);
  EXPECT_EQ(o.subtype, fe::CrossSubtype::multiple);
  EXPECT_EQ(o.metrics.strands, 2u);
}

TEST(Classify, CrossOffsetWhenReinitiatedAlongTheBand) {
  fe::ClassifyInput in = base();
  hydraulic(in, 37.0);
  line(in, 40.0, 0.0, 40.0, 20.0, 0.04, fe::CrackType::tensile, true);
  line(in, 43.0, 20.0, 70.0, 20.0, 0.07);
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::cross);
  EXPECT_EQ(o.subtype, fe::CrossSubtype::offset);
  ASSERT_TRUE(o.metrics.offset.has_value());
  EXPECT_NEAR(*o.metrics.offset, 20.0 * kMm, 1e-12);
  EXPECT_NEAR(*o.metrics.reinitiation_along, 20.0 * kMm, 1e-12);
  EXPECT_EQ(o.metrics.strands, 1u);
}

TEST(Classify, ObliqueStraightCrossingIsNotAnOffset) {
  // theta 30 deg: a path along x meets the band 10 mm apart (along it) on
  // its two sides; that shift is the geometry of a straight path.
  const double theta = kPi / 6.0;
  fe::ClassifyInput in = base(theta);
  hydraulic(in, 34.0);
  line(in, 36.0, 0.0, 44.0, 0.0, 0.04, fe::CrackType::tensile, true);
  line(in, 46.0, 0.0, 85.0, 0.0, 0.05);
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::cross);
  EXPECT_EQ(o.subtype, fe::CrossSubtype::single);
  ASSERT_TRUE(o.metrics.offset.has_value());
  EXPECT_LT(*o.metrics.offset, 1e-9);
  EXPECT_NEAR(o.metrics.normal_stress, 3e6 + 10e6 * 0.25, 1e-6);
  EXPECT_NEAR(o.metrics.shear_stress, 5e6 * std::sin(2.0 * theta), 1e-6);
}

TEST(Classify, FractureLeavingPastTheBandsEndIsNotACrossing) {
  // theta 30 deg: the fracture meets the band, runs along it (and one grain
  // beyond its far edge), and leaves past its end along x. Past the end
  // there is no far side: it went along the pre-fracture, not through it.
  const double theta = kPi / 6.0;
  const double c = std::cos(theta), s = std::sin(theta);
  auto x_of = [&](double al, double ac) { return 40.0 + al * c - ac * s; };
  auto y_of = [&](double al, double ac) { return al * s + ac * c; };
  fe::ClassifyInput in = base(theta);
  hydraulic(in, 34.0);
  line(in, x_of(0, 0), y_of(0, 0), x_of(38, 0), y_of(38, 0), 0.04, fe::CrackType::tensile, true);
  line(in, x_of(25, -3.5), y_of(25, -3.5), x_of(39.5, -3.5), y_of(39.5, -3.5), 0.08);
  line(in, 77.5, 17.0, 107.5, 17.0, 0.1);  // past the end (along > 40 mm), along x
  for (double al = -40.0; al <= 40.0; al += 1.0) in.pressure.push_back({x_of(al, 0) * kMm, y_of(al, 0) * kMm, 8e6, 1e-7});
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::dilate);
  EXPECT_EQ(o.metrics.tip_cracks, 31u);
  EXPECT_EQ(o.metrics.far_cracks, 15u);
  EXPECT_NEAR(o.metrics.far_reach, 1.0 * kMm, 1e-9);
  EXPECT_EQ(o.metrics.crossing_cracks, 0u);
  // The same path turning back behind the band (within its length) crosses.
  line(in, x_of(38, -4), y_of(38, -4), x_of(30, -20), y_of(30, -20), 0.2);
  o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::cross);
  EXPECT_EQ(o.metrics.tip_cracks, 31u);
}

TEST(Classify, ShallowFarSideDamageIsNotACrossing) {
  fe::ClassifyInput in = base();
  hydraulic(in, 37.0);
  line(in, 40.0, -20.0, 40.0, 20.0, 0.04, fe::CrackType::tensile, true);
  line(in, 43.0, -20.0, 43.0, 20.0, 0.06);  // one grain beyond the far edge
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_NE(o.cls, fe::InteractionClass::cross);
  EXPECT_EQ(o.metrics.far_cracks, 41u);
  EXPECT_NEAR(o.metrics.far_reach, 0.5 * kMm, 1e-12);
  EXPECT_EQ(o.metrics.crossing_cracks, 0u);
}

TEST(Classify, CracksBeforeInjectionAreOnlyCounted) {
  fe::ClassifyInput in = base();
  line(in, 5.5, 0.0, 37.0, 0.0, -1.0);  // confinement damage, before injection
  fe::PrefractureOutcome o = fe::classify(in);
  EXPECT_EQ(o.cls, fe::InteractionClass::not_reached);
  EXPECT_EQ(o.metrics.cracks_before_injection, 32u);
}

TEST(Classify, ReclassifiedWithOtherThresholds) {
  fe::ClassifyInput in = base();
  hydraulic(in, 37.0);
  line(in, 38.0, 0.0, 42.0, 0.0, 0.04, fe::CrackType::tensile, true);
  line(in, 43.0, 0.0, 70.0, 0.0, 0.05);
  line(in, 40.0, -30.0, 40.0, -2.0, 0.06, fe::CrackType::tensile, true);
  band_pressure(in, -40.0, 40.0, 15e6);
  fe::ClassifyThresholds th;
  EXPECT_EQ(fe::classify(in, th).cls, fe::InteractionClass::cross);
  // Demand a reach of the whole half-length: 27.5 mm is no longer a crossing,
  // the pressurised band makes it a dilation.
  th.cross_fraction = 1.0;
  fe::PrefractureOutcome o = fe::classify(in, th);
  EXPECT_EQ(o.cls, fe::InteractionClass::dilate);
  EXPECT_NEAR(o.metrics.far_reach, 27.5 * kMm, 1e-12);
  // And with more tensile cracks in the band required than there are: arrest.
  th.dilate_min_tensile = 1000;
  EXPECT_EQ(fe::classify(in, th).cls, fe::InteractionClass::arrest);
}
