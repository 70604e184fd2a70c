// The shipped calibrated sets reach their targets in fresh virtual lab
// tests on their calibration specimens (E and T within 10%, nu within 0.03),
// also on packings (seeds) the calibration did not use.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <initializer_list>

#include <gtest/gtest.h>

#include "engine/labtest.h"
#include "engine/materials.h"

namespace fe = fracmap::engine;

namespace {

// The calibration specimen of set c, genesis seed `seed`.
fe::SpecimenSpec calibration_spec(const fe::CalibratedMaterial& c, std::uint64_t seed = 1) {
  fe::SpecimenSpec spec;
  spec.width = c.lab_width;
  spec.height = c.lab_height;
  spec.radius_min = c.radius_min;
  spec.radius_ratio = c.radius_ratio;
  spec.seed = seed;
  return spec;
}

// Means of E, nu and T (elastic and direct tension tests) over the packings
// of `seeds` of set c, each printed; `each`, when given, measures more on
// every specimen.
struct Means {
  double e = 0.0, nu = 0.0, t = 0.0;
};
void ensemble_means(const fe::CalibratedMaterial& c, std::initializer_list<std::uint64_t> seeds,
                    Means& out, const std::function<void(const fe::Specimen&)>& each = {}) {
  const double n = static_cast<double>(seeds.size());
  for (std::uint64_t seed : seeds) {
    fe::Specimen s = fe::make_specimen(c.micro, calibration_spec(c, seed));
    auto [u, ten] = fe::elastic_and_tension(s, fe::LabOptions{});
    ASSERT_EQ(u.status, fe::RunStatus::ok);
    ASSERT_EQ(ten.status, fe::RunStatus::ok);
    std::printf("seed %llu: E %.3f GPa, nu %.3f, T %.3f MPa\n", static_cast<unsigned long long>(seed),
                u.youngs_modulus / 1e9, u.poisson_ratio, ten.tensile_strength / 1e6);
    out.e += u.youngs_modulus / n;
    out.nu += u.poisson_ratio / n;
    out.t += ten.tensile_strength / n;
    if (each) each(s);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

void check_set(std::string_view material, std::string_view fidelity) {
  const fe::CalibratedMaterial* c = fe::find_calibrated(material, fidelity);
  ASSERT_NE(c, nullptr);
  fe::Specimen s = fe::make_specimen(c->micro, calibration_spec(*c));
  auto [u, t] = fe::elastic_and_tension(s, fe::LabOptions{});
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
// The calibration meets the targets with the mean over packings (seeds 1-3);
// the mean over three packings it did not see meets them too. Single
// packings of the fast box scatter (seed 4: E -6 %, nu -0.03, T +9 %, and a
// UCS of 12 MPa against 20 MPa), so the check is on the ensemble.
TEST(LabTest, LabMaterialFastReachesTargetsOnUnseenPackings) {
  const fe::CalibratedMaterial* c = fe::find_calibrated("lab", "fast");
  ASSERT_NE(c, nullptr);
  Means m;
  ASSERT_NO_FATAL_FAILURE(ensemble_means(*c, {4, 5, 6}, m));
  const double e = m.e, nu = m.nu, t = m.t;
  EXPECT_NEAR(e / c->target_E, 1.0, 0.10) << "mean E " << e;
  EXPECT_NEAR(nu, c->target_nu, 0.03) << "mean nu";
  EXPECT_NEAR(t / c->target_T, 1.0, 0.10) << "mean T " << t;
}

// The fast set's ensemble (its calibration seeds 1-3) meets E, nu and T
// within the calibration's tolerances, and its UCS is the recorded one.
// The UCS target (28.5 MPa) is out of reach of the shear-to-tensile ratio:
// doubling tau_c/sigma_c moves the mean UCS by under the 5 % tolerance
// (the compression test's bonds break in tension, docs/decisions/0017).
TEST(LabTest, LabMaterialFastUcsAsFarAsTheShearRatioReaches) {
  const fe::CalibratedMaterial* c = fe::find_calibrated("lab", "fast");
  ASSERT_NE(c, nullptr);
  ASSERT_GT(c->target_ucs, 0.0);
  fe::Material doubled = c->micro;
  doubled.bond_shear_mean *= 2.0;
  doubled.bond_shear_std *= 2.0;
  double ucs = 0.0, ucs_doubled = 0.0;
  Means m;
  ASSERT_NO_FATAL_FAILURE(ensemble_means(*c, {1, 2, 3}, m, [&](const fe::Specimen& s) {
    fe::UniaxialResult f = fe::uniaxial_test(s, fe::LabOptions{});
    fe::UniaxialResult g = fe::uniaxial_test(fe::with_material(s, doubled), fe::LabOptions{});
    ASSERT_EQ(f.status, fe::RunStatus::ok);
    ASSERT_EQ(g.status, fe::RunStatus::ok);
    std::printf("  UCS %.2f MPa (tau_c doubled: %.2f)\n", f.ucs / 1e6, g.ucs / 1e6);
    ucs += f.ucs / 3.0;
    ucs_doubled += g.ucs / 3.0;
  }));
  const double e = m.e, nu = m.nu, t = m.t;
  EXPECT_NEAR(e / c->target_E, 1.0, 0.03) << "mean E " << e;
  EXPECT_NEAR(nu, c->target_nu, 0.01) << "mean nu";
  EXPECT_NEAR(t / c->target_T, 1.0, 0.04) << "mean T " << t;
  EXPECT_NEAR(ucs / c->ucs, 1.0, 0.01) << "mean UCS " << ucs;
  EXPECT_NEAR(ucs_doubled / ucs, 1.0, 0.05) << "mean UCS, tau_c doubled " << ucs_doubled;
}

TEST(LabTest, FieldMaterialFastReachesTargets) { check_set("field", "fast"); }
// The paper sets are calibrated on their scene's box (27,000 disks for lab,
// a genesis of ~15 min here): a full-resolution check, not a ctest. Reproduce
// with `fracmap labtest --material lab --fidelity paper --width 0.3
// --height 0.3` (docs/decisions/0011).

// Notched direct tension gives a toughness that does not depend on the
// notch length (LEFM: sigma sqrt(pi a sec(pi a / W)) constant), and the
// notch weakens the specimen.
TEST(LabTest, NotchedTensionGivesALengthIndependentToughness) {
  const fe::CalibratedMaterial* c = fe::find_calibrated("lab", "fast");
  ASSERT_NE(c, nullptr);
  // A strip twice as tall as wide: the width correction is for long strips
  // (on the square box a/W = 0.3 reads 10 % above a/W = 0.2).
  fe::SpecimenSpec spec = calibration_spec(*c);
  spec.width = 0.5 * spec.height;
  fe::Specimen s = fe::make_specimen(c->micro, spec);
  fe::TensileResult plain = fe::direct_tension_test(s, fe::LabOptions{});
  fe::LabOptions o;
  o.notch_half_length = 0.2 * spec.width;
  fe::TensileResult shorter = fe::direct_tension_test(s, o);
  o.notch_half_length = 0.3 * spec.width;
  fe::TensileResult longer = fe::direct_tension_test(s, o);
  ASSERT_EQ(shorter.status, fe::RunStatus::ok);
  ASSERT_EQ(longer.status, fe::RunStatus::ok);
  EXPECT_LT(shorter.tensile_strength, plain.tensile_strength);
  EXPECT_LT(longer.tensile_strength, shorter.tensile_strength);
  EXPECT_GT(shorter.fracture_toughness, 0.0);
  EXPECT_NEAR(longer.fracture_toughness / shorter.fracture_toughness, 1.0, 0.10)
      << shorter.fracture_toughness << " " << longer.fracture_toughness;
  EXPECT_EQ(plain.fracture_toughness, 0.0);
}

namespace {

// ~3 cm of the fast lab material, ~600 disks: the permeability test takes ~2 s.
fe::Specimen small_lab_specimen() {
  const fe::CalibratedMaterial* c = fe::find_calibrated("lab", "fast");
  fe::SpecimenSpec spec;
  spec.width = spec.height = 0.03;
  spec.radius_min = 0.5e-3;
  spec.radius_ratio = c->radius_ratio;
  spec.seed = 3;
  return fe::make_specimen(c->micro, spec);
}

fe::PermeabilityOptions permeability_options() {
  fe::PermeabilityOptions o;
  o.sigma_x = 10e6;
  o.sigma_y = 5e6;
  o.permeability = 0.1 * 9.869233e-16;
  return o;
}

void print_state(const char* name, const fe::PermeabilityState& st) {
  std::printf("%s: specified %.4g formula %.4g Darcy x %.4g y %.4g network x %.4g y %.4g m^2, "
              "w0 %.4g m, F0 %.4g N, %zu pipes\n",
              name, st.specified, st.formula, st.darcy_x, st.darcy_y, st.network_x, st.network_y,
              st.residual_aperture, st.aperture_force, st.pipes);
}

}  // namespace

// Uniform apertures (F0 huge: w = w0 on every compressed pipe): Darcy flow
// along x and y matches the affine estimate (1/(12 A)) sum L w^3 cos^2, and
// the reference's formula, without the orientation average, is about twice
// it (isotropic network), unloaded and confined.
TEST(LabTest, PermeabilityDarcyMatchesNetworkWithUniformApertures) {
  fe::PermeabilityOptions o = permeability_options();
  o.aperture_force = 1e300;
  fe::PermeabilityResult r = fe::permeability_test(small_lab_specimen(), o);
  ASSERT_EQ(r.status, fe::RunStatus::ok);
  for (const fe::PermeabilityState* st : {&r.unloaded, &r.loaded}) {
    print_state(st == &r.loaded ? "loaded" : "unloaded", *st);
    ASSERT_GT(st->darcy_x, 0.0);
    ASSERT_GT(st->darcy_y, 0.0);
    EXPECT_NEAR(st->darcy_x / st->network_x, 1.0, 0.10);
    EXPECT_NEAR(st->darcy_y / st->network_y, 1.0, 0.10);
    EXPECT_NEAR(st->formula / st->darcy() / 2.0, 1.0, 0.25);
  }
}

// The aperture law under confinement: the walls reach their stresses, the
// compressed pipes narrow (formula below specified, both below the
// unloaded values), Darcy stays under the affine estimate (an upper bound:
// the flow avoids the narrow pipes), and the unloaded network carried into
// the confined state, with its genesis F0, closes further than a network
// built there.
TEST(LabTest, PermeabilityUnderConfinement) {
  fe::PermeabilityOptions o = permeability_options();
  fe::PermeabilityResult r = fe::permeability_test(small_lab_specimen(), o);
  ASSERT_EQ(r.status, fe::RunStatus::ok);
  EXPECT_NEAR(r.loaded.stress_x / o.sigma_x, 1.0, 0.05);
  EXPECT_NEAR(r.loaded.stress_y / o.sigma_y, 1.0, 0.05);
  print_state("unloaded", r.unloaded);
  print_state("loaded", r.loaded);
  print_state("carried", r.carried);
  for (const fe::PermeabilityState* st : {&r.unloaded, &r.loaded, &r.carried}) {
    ASSERT_GT(st->darcy_x, 0.0);
    ASSERT_GT(st->darcy_y, 0.0);
    EXPECT_LT(st->darcy_x, 1.1 * st->network_x);
    EXPECT_LT(st->darcy_y, 1.1 * st->network_y);
    EXPECT_LT(st->formula, st->specified);
  }
  EXPECT_LT(r.loaded.formula, r.unloaded.formula);
  EXPECT_LT(r.loaded.darcy(), r.unloaded.darcy());
  // sigma_x > sigma_y closes the pipes that carry flow along y the most.
  EXPECT_LT(r.loaded.darcy_y, r.loaded.darcy_x);
  EXPECT_GT(r.loaded.aperture_force, r.unloaded.aperture_force);
  EXPECT_EQ(r.carried.residual_aperture, r.unloaded.residual_aperture);
  EXPECT_EQ(r.carried.aperture_force, r.unloaded.aperture_force);
  EXPECT_LT(r.carried.formula, r.loaded.formula);
}
