// Unit conversion at load: every spelling of a value gives the same SI double.
#include <gtest/gtest.h>

#include <numbers>
#include <string>

#include "studies/scene_file.h"
#include "studies/study.h"

namespace {

using fracmap::engine::Scene;
using fracmap::study::InputError;
using fracmap::study::load_scene_text;

Scene scene(const std::string& body) {
  return load_scene_text("preset = \"zhou2008-lab\"\n" + body, "test.toml");
}

// The first diagnostic's message, or "" when the text loads.
std::string error_of(const std::string& body) {
  try {
    scene(body);
  } catch (const InputError& e) {
    return e.diagnostics().front().str();
  }
  return "";
}

TEST(StudyUnits, StressSpellingsAgree) {
  const double want = 13e6;
  EXPECT_EQ(scene("[confinement]\nsigma_H = \"13 MPa\"\n").sigma_H, want);
  EXPECT_EQ(scene("[confinement]\nsigma_H_MPa = 13\n").sigma_H, want);
  EXPECT_EQ(scene("[confinement]\nsigma_H_MPa = 13.0\n").sigma_H, want);
  EXPECT_EQ(scene("[confinement]\nsigma_H = 13e6\n").sigma_H, want);
  EXPECT_EQ(scene("[confinement]\nsigma_H = 13000000\n").sigma_H, want);
  EXPECT_EQ(scene("[confinement]\nsigma_H = \"13000 kPa\"\n").sigma_H, want);
  EXPECT_EQ(scene("[confinement]\nsigma_H = \"0.013GPa\"\n").sigma_H, want);
  EXPECT_EQ(scene("[material]\nbond_modulus_GPa = 8\n").material.bond_modulus, 8e9);
}

TEST(StudyUnits, Angles) {
  const double want = 30 * std::numbers::pi / 180.0;
  EXPECT_EQ(scene("[[prefracture]]\ntheta_deg = 30\n").prefractures[0].theta, want);
  EXPECT_EQ(scene("[[prefracture]]\ntheta = \"30 deg\"\n").prefractures[0].theta, want);
  EXPECT_EQ(scene("[[prefracture]]\ntheta = 0.5\n").prefractures[0].theta, 0.5);
  EXPECT_EQ(scene("[[prefracture]]\ntheta_rad = 0.5\n").prefractures[0].theta, 0.5);
}

TEST(StudyUnits, LengthsAreExactDecimals) {
  // Dividing by 1000 (not multiplying by 0.001) gives the double nearest the decimal.
  EXPECT_EQ(scene("[[prefracture]]\ndistance_mm = 40\n").prefractures[0].distance, 0.04);
  EXPECT_EQ(scene("[[prefracture]]\ndistance = \"4 cm\"\n").prefractures[0].distance, 0.04);
  EXPECT_EQ(scene("[[prefracture]]\ndistance = \"0.04 m\"\n").prefractures[0].distance, 0.04);
  EXPECT_EQ(scene("[[prefracture]]\nthickness_mm = 5\n").prefractures[0].thickness, 0.005);
  EXPECT_EQ(scene("[specimen]\nwidth_mm = 300\nheight_m = 0.3\n").specimen.width, 0.3);
  EXPECT_EQ(scene("[borehole]\nradius = \"5 mm\"\n").borehole_radius, 0.005);
}

TEST(StudyUnits, PermeabilityViscosityTimeRate) {
  const double md = 9.869233e-16;
  EXPECT_EQ(scene("[fluid]\npermeability = \"0.021 md\"\n").fluid.permeability, 0.021 * md);
  EXPECT_EQ(scene("[fluid]\npermeability_mD = 0.021\n").fluid.permeability, 0.021 * md);
  EXPECT_EQ(scene("[fluid]\npermeability = \"2e-17 m^2\"\n").fluid.permeability, 2e-17);
  EXPECT_DOUBLE_EQ(scene("[fluid]\npermeability = \"1 D\"\n").fluid.permeability, 1000 * md);
  EXPECT_EQ(scene("[fluid]\nviscosity = \"135 mPa*s\"\n").fluid.viscosity, 0.135);
  EXPECT_EQ(scene("[fluid]\nviscosity = \"135 cP\"\n").fluid.viscosity, 0.135);
  EXPECT_EQ(scene("[fluid]\nviscosity_Pa_s = 0.135\n").fluid.viscosity, 0.135);
  EXPECT_EQ(scene("[fluid]\nviscosity = \"0.135 Pa.s\"\n").fluid.viscosity, 0.135);
  EXPECT_EQ(scene("[fluid]\nviscosity_mPa_s = 1\n").fluid.viscosity, 0.001);
  EXPECT_EQ(scene("[injection]\nduration_ms = 3000\n").injection.duration, 3.0);
  EXPECT_EQ(scene("[injection]\nduration = \"2 min\"\n").injection.duration, 120.0);
  EXPECT_EQ(scene("[injection]\nduration_h = 3\n").injection.duration, 10800.0);
  EXPECT_EQ(scene("[injection]\nrate = \"1 mL/s\"\n").injection.rate, 1e-6);
  EXPECT_EQ(scene("[injection]\nrate_m3_s = 1e-6\n").injection.rate, 1e-6);
  EXPECT_EQ(scene("[material]\ndensity = \"2.65 g/cm^3\"\n").material.density, 2650.0);
}

TEST(StudyUnits, ArraysConvertEachElement) {
  const Scene a = scene("[outputs]\nsnapshot_times_ms = [500, 1500]\n");
  const Scene b = scene("[outputs]\nsnapshot_times = [\"0.5 s\", \"1500 ms\"]\n");
  ASSERT_EQ(a.outputs.snapshot_times.size(), 2U);
  EXPECT_EQ(a.outputs.snapshot_times, b.outputs.snapshot_times);
  EXPECT_EQ(a.outputs.snapshot_times[1], 1.5);
}

TEST(StudyUnits, BadUnitsAreLocatedAndListValidSpellings) {
  std::string e = error_of("[confinement]\nsigma_H = \"13 Mpa\"\n");
  EXPECT_NE(e.find("test.toml:3:11:"), std::string::npos) << e;
  EXPECT_NE(e.find("Pa, kPa, MPa, GPa"), std::string::npos) << e;
  e = error_of("[confinement]\nsigma_H_Mpa = 13\n");
  EXPECT_NE(e.find("test.toml:3:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("_MPa"), std::string::npos) << e;
  e = error_of("[[prefracture]]\nstrength_ratio = \"0.5 MPa\"\n");
  EXPECT_NE(e.find("dimensionless"), std::string::npos) << e;
  e = error_of("[confinement]\nsigma_H_MPa = \"13 MPa\"\n");
  EXPECT_NE(e.find("unit given twice"), std::string::npos) << e;
  e = error_of("[confinement]\nsigma_H = \"13\"\n");
  EXPECT_NE(e.find("has no unit"), std::string::npos) << e;
  e = error_of("[fluid]\nviscosity = \"1 Pa\"\n");
  EXPECT_NE(e.find("mPa*s"), std::string::npos) << e;
}

TEST(StudyUnits, PlainNumbersAreSiAndOutOfRangeHintsAtUnits) {
  // theta = 30 is 30 rad: out of range, and the message says how to write degrees.
  const std::string e = error_of("[[prefracture]]\ntheta = 30\n");
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("deg"), std::string::npos) << e;
}

TEST(StudyUnits, StudyAliasesTakeUnitsToo) {
  const auto s = fracmap::study::load_study_text(
      "[study]\nscene = \"zhou2008-lab\"\n[axes]\nL_d_mm = [40]\nviscosity = [\"1 cP\"]\n"
      "stress_kPa = [{sigma_H = 13000, sigma_h_MPa = 3}]\n",
      "s.toml", ".");
  ASSERT_EQ(s.points.size(), 1U);
  const Scene& sc = s.points[0].scene;
  EXPECT_EQ(sc.prefractures[0].distance, 0.04);
  EXPECT_EQ(sc.fluid.viscosity, 0.001);
  EXPECT_EQ(sc.sigma_H, 13e6);
  EXPECT_EQ(sc.sigma_h, 3e6);
}

}  // namespace

TEST(StudyUnits, AnalysisSettingsReachTheScene) {
  Scene s = scene(
      "[analysis]\ncluster_diameters = 4\nshear_wave_speed = \"1.5 km/s\"\ntype_threshold = 0.25\n"
      "dilate_front_fraction = 0.4\ndilate_min_tensile = 3\ncross_min_cracks = 5\n"
      "arrest_volume_ratio = 1.5\narrest_min_shear = 4\narrest_pressure_ratio = 0.3\n");
  EXPECT_EQ(s.analysis.seismic.cluster_diameters, 4.0);
  EXPECT_EQ(s.analysis.seismic.shear_wave_speed, 1500.0);
  EXPECT_EQ(s.analysis.seismic.type_threshold, 0.25);
  EXPECT_EQ(s.analysis.classify.dilate_front_fraction, 0.4);
  EXPECT_EQ(s.analysis.classify.arrest_volume_ratio, 1.5);
  EXPECT_EQ(s.analysis.classify.arrest_min_shear, 4u);
  EXPECT_EQ(s.analysis.classify.arrest_pressure_ratio, 0.3);
  EXPECT_EQ(s.analysis.classify.dilate_min_tensile, 3u);
  EXPECT_EQ(s.analysis.classify.cross_min_cracks, 5u);
  EXPECT_EQ(scene("[analysis]\nshear_wave_speed_m_s = 2100\n").analysis.seismic.shear_wave_speed, 2100.0);
  // Defaults stay when the section is absent.
  EXPECT_EQ(scene("").analysis.classify.link_diameters, 3.0);
  EXPECT_EQ(scene("").analysis.seismic.shear_wave_speed, 0.0);
  std::string u = error_of("prefracture = []\n[injection]\nuntil = \"decided\"\n");
  EXPECT_NE(u.find("test.toml:4:1:"), std::string::npos) << u;
  EXPECT_NE(u.find("injection.until = \"decided\" waits for a pre-fracture"), std::string::npos) << u;
  EXPECT_NE(error_of("[injection]\nuntil = \"later\"\n").find("duration, decided"), std::string::npos);
  std::string e = error_of("[analysis]\ndilate_front_fraction = 2.5\n");
  EXPECT_NE(e.find("test.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("[0, 2]"), std::string::npos) << e;
}
