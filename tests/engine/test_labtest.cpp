// The shipped calibrated sets reach their targets in fresh virtual lab
// tests on their calibration specimens (E and T within 10%, nu within 0.03).
#include <cmath>

#include <gtest/gtest.h>

#include "engine/labtest.h"
#include "engine/materials.h"

namespace fe = fracmap::engine;

namespace {

void check_set(std::string_view material, std::string_view fidelity) {
  const fe::CalibratedMaterial* c = fe::find_calibrated(material, fidelity);
  ASSERT_NE(c, nullptr);
  fe::SpecimenSpec spec;
  spec.width = c->lab_width;
  spec.height = c->lab_height;
  spec.radius_min = c->radius_min;
  spec.radius_ratio = c->radius_ratio;
  fe::Specimen s = fe::make_specimen(c->micro, spec);
  fe::LabOptions elastic;
  elastic.elastic_strain = 4e-4;
  fe::UniaxialResult u = fe::uniaxial_test(s, elastic);
  fe::TensileResult t = fe::direct_tension_test(s, fe::LabOptions{});
  EXPECT_EQ(u.status, fe::RunStatus::ok);
  EXPECT_EQ(t.status, fe::RunStatus::ok);
  EXPECT_NEAR(u.youngs_modulus / c->target_E, 1.0, 0.10) << "E " << u.youngs_modulus;
  EXPECT_NEAR(u.poisson_ratio, c->target_nu, 0.03);
  EXPECT_NEAR(t.tensile_strength / c->target_T, 1.0, 0.10) << "T " << t.tensile_strength;
  EXPECT_GT(t.cracks_tensile, t.cracks_shear) << "direct tension fails in tension";
  // Compression to failure on the same specimen: a peak, cracks, and the low
  // UCS/T of round disks (PHYSICS.md: 3-5).
  fe::UniaxialResult f = fe::uniaxial_test(s, fe::LabOptions{});
  EXPECT_EQ(f.status, fe::RunStatus::ok);
  EXPECT_GT(f.cracks_tensile + f.cracks_shear, 50u);
  ASSERT_FALSE(f.curve.empty());
  EXPECT_LT(f.curve.back().axial_stress, f.ucs);  // stopped after the peak
  EXPECT_GT(f.ucs / t.tensile_strength, 2.0);
  EXPECT_LT(f.ucs / t.tensile_strength, 8.0);
}

}  // namespace

TEST(LabTest, LabMaterialFastReachesTargets) { check_set("lab", "fast"); }

TEST(LabTest, FieldMaterialFastReachesTargets) { check_set("field", "fast"); }
TEST(LabTest, LabMaterialPaperReachesTargets) { check_set("lab", "paper"); }
