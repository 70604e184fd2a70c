// Expansion golden tests: counts, order, linked axes, exclusions, extra
// points, ranges, seeds, overrides, fidelity and scene files.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "studies/presets.h"
#include "studies/scene_schema.h"
#include "studies/study.h"

namespace {

using namespace fracmap::study;

constexpr double kDeg = std::numbers::pi / 180.0;

Study load(const std::string& text) { return load_study_text(text, "t.toml", "."); }

const std::string kHead = "[study]\nscene = \"zhou2008-lab\"\nfidelity = \"fast\"\n";

std::vector<std::string> labels(const Study& s, std::size_t axis) {
  std::vector<std::string> out;
  for (const auto& p : s.points) out.push_back(p.values.at(axis).label);
  return out;
}

TEST(StudyExpand, ShippedZhouMatrix) {
  const Study s = load_study(std::filesystem::path(FRACMAP_STUDIES_DIR) / "zhou2008.toml");
  EXPECT_EQ(s.name, "zhou2008");
  EXPECT_EQ(s.fidelity, "fast");
  ASSERT_EQ(s.points.size(), 12U);
  const double pairs[4][2] = {{13, 3}, {10, 3}, {10, 5}, {8, 5}};
  const double thetas[3] = {30, 60, 90};
  std::set<std::string> ids;
  for (std::size_t i = 0; i < 12; ++i) {
    const auto& p = s.points[i];
    EXPECT_EQ(p.index, i);
    EXPECT_EQ(p.scene.prefractures.at(0).theta, thetas[i / 4] * kDeg) << i;
    EXPECT_EQ(p.scene.sigma_H, pairs[i % 4][0] * 1e6) << i;
    EXPECT_EQ(p.scene.sigma_h, pairs[i % 4][1] * 1e6) << i;
    EXPECT_EQ(p.scene.prefractures[0].strength_ratio, 0.5);
    EXPECT_EQ(p.scene.prefractures[0].aperture_ratio, 2.0);
    EXPECT_NEAR(estimated_particle_count(p.scene.specimen), 3000, 1e-6);
    ids.insert(p.run_id);
  }
  EXPECT_EQ(ids.size(), 12U);
  EXPECT_EQ(s.points[1].values[1].label, "sigma_H=10 sigma_h=3");
  EXPECT_EQ(s.points[1].values[1].json, "{\"sigma_H\":10,\"sigma_h\":3}");
}

TEST(StudyExpand, ProductOrderLastAxisFastest) {
  const Study s = load(kHead + "[axes]\nalpha = [0.25, 0.5]\ntheta_deg = [30, 60, 90]\n"
                               "beta = [2, 4]\n");
  ASSERT_EQ(s.points.size(), 12U);
  EXPECT_EQ(s.axes, (std::vector<std::string>{"alpha", "theta_deg", "beta"}));
  EXPECT_EQ(labels(s, 0), (std::vector<std::string>{"0.25", "0.25", "0.25", "0.25", "0.25",
                                                    "0.25", "0.5", "0.5", "0.5", "0.5", "0.5",
                                                    "0.5"}));
  EXPECT_EQ(labels(s, 1), (std::vector<std::string>{"30", "30", "60", "60", "90", "90", "30",
                                                    "30", "60", "60", "90", "90"}));
  EXPECT_EQ(labels(s, 2), (std::vector<std::string>{"2", "4", "2", "4", "2", "4", "2", "4", "2",
                                                    "4", "2", "4"}));
  EXPECT_EQ(s.points[7].scene.prefractures[0].strength_ratio, 0.5);
  EXPECT_EQ(s.points[7].scene.prefractures[0].theta, 30 * kDeg);
  EXPECT_EQ(s.points[7].scene.prefractures[0].aperture_ratio, 4.0);
}

TEST(StudyExpand, SeedsVaryFastest) {
  const Study s = load(kHead + "seeds = [7, 3]\n[axes]\ntheta_deg = [30, 60]\n");
  ASSERT_EQ(s.points.size(), 4U);
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{7, 3}));
  const std::uint64_t seeds[] = {7, 3, 7, 3};
  const double thetas[] = {30, 30, 60, 60};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.points[i].seed, seeds[i]);
    EXPECT_EQ(s.points[i].scene.specimen.seed, seeds[i]);
    EXPECT_EQ(s.points[i].scene.prefractures[0].theta, thetas[i] * kDeg);
  }
  EXPECT_NE(s.points[0].run_id, s.points[1].run_id);
}

TEST(StudyExpand, LinkedFormsAgreeAndKeepFileOrder) {
  const Study inline_form =
      load(kHead + "[axes]\ntheta_deg = [30, 90]\n"
                   "stress_MPa = [{sigma_H = 13, sigma_h = 3}, {sigma_H = 8, sigma_h = 5}]\n");
  // [[linked]] written after [axes] comes after its axes.
  const Study table_form = load(kHead + "[axes]\ntheta_deg = [30, 90]\n"
                                        "[[linked]]\nname = \"stress\"\n"
                                        "keys = [\"sigma_H_MPa\", \"sigma_h\"]\n"
                                        "values = [[13, \"3 MPa\"], [8, 5e6]]\n");
  ASSERT_EQ(inline_form.points.size(), 4U);
  ASSERT_EQ(table_form.points.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(inline_form.points[i].run_id, table_form.points[i].run_id) << i;
  }
  EXPECT_EQ(table_form.axes, (std::vector<std::string>{"theta_deg", "stress"}));
  // Written first, the linked axis is the outer one.
  const Study first = load(kHead + "[[linked]]\nkeys = [\"sigma_H_MPa\", \"sigma_h_MPa\"]\n"
                                   "values = [[13, 3], [8, 5]]\n[axes]\ntheta_deg = [30, 90]\n");
  EXPECT_EQ(first.axes, (std::vector<std::string>{"sigma_H_MPa+sigma_h_MPa", "theta_deg"}));
  EXPECT_EQ(first.points[1].scene.sigma_H, 13e6);
  EXPECT_EQ(first.points[1].scene.prefractures[0].theta, 90 * kDeg);
}

TEST(StudyExpand, ExclusionsDropMatchingProductPoints) {
  const std::string axes =
      "[axes]\ntheta_deg = [30, 60, 90]\n"
      "stress_MPa = [{sigma_H = 13, sigma_h = 3}, {sigma_H = 10, sigma_h = 3},"
      " {sigma_H = 10, sigma_h = 5}, {sigma_H = 8, sigma_h = 5}]\n";
  const Study one = load(kHead + axes +
                         "[[exclude]]\ntheta_deg = 90\nstress_MPa = {sigma_H = 8, sigma_h = 5}\n");
  ASSERT_EQ(one.points.size(), 11U);
  for (const auto& p : one.points) {
    EXPECT_FALSE(p.scene.prefractures[0].theta == 90 * kDeg && p.scene.sigma_H == 8e6);
  }
  const Study row = load(kHead + axes + "[[exclude]]\ntheta = \"60 deg\"\n"
                                        "[[exclude]]\nsigma_h_MPa = 5\nsigma_H_MPa = 10\n");
  // 12 - 4 (theta 60) - 2 (the (10, 5) pair at 30 and 90).
  EXPECT_EQ(row.points.size(), 6U);
  for (std::size_t i = 0; i < row.points.size(); ++i) EXPECT_EQ(row.points[i].index, i);
}

TEST(StudyExpand, ExclusionsThatRemoveEveryPointAreAnInputError) {
  // Issue 19: such a study crashed `fracmap validate` and ran 0 runs.
  const std::string text = kHead + "[axes]\ntheta_deg = [30, 60]\n"
                                   "[[exclude]]\ntheta_deg = 30\n[[exclude]]\ntheta_deg = 60\n";
  try {
    load(text);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const auto& d = e.diagnostics();
    ASSERT_EQ(d.size(), 1U) << e.what();
    EXPECT_EQ(d[0].where.line, 6U);  // the first [[exclude]]
    EXPECT_NE(d[0].message.find("the study has no points"), std::string::npos) << d[0].message;
  }
  // With an extra point there is something to run.
  EXPECT_EQ(load(text + "[[points]]\ntheta_deg = 45\n").points.size(), 1U);
}

TEST(StudyExpand, DuplicateAxisValuesAreFoundInALongAxis) {
  // Issue 19: the duplicate scan was quadratic (10^5 values took 61 s).
  std::string values;
  for (int i = 0; i < 20000; ++i) values += fmt::format("{}{}", i ? ", " : "", 0.1 + 1e-6 * i);
  try {
    load(kHead + "[axes]\nalpha = [" + values + ", 0.1]\n");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1U) << e.what();
    EXPECT_NE(e.diagnostics()[0].message.find("duplicate value 0.1 (also at 5:10)"), std::string::npos)
        << e.diagnostics()[0].message;
  }
}

TEST(StudyExpand, ExtraPointsComeAfterTheProduct) {
  const Study s = load(kHead + "seeds = [1, 2]\n[axes]\ntheta_deg = [30, 60]\n"
                               "[[points]]\ntheta_deg = 45\nsigma_H_MPa = 12\n"
                               "[[points]]\nstress_MPa = {sigma_H = 14, sigma_h = 4}\n");
  ASSERT_EQ(s.points.size(), 8U);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_FALSE(s.points[i].extra);
  EXPECT_TRUE(s.points[4].extra);
  EXPECT_EQ(s.points[4].scene.prefractures[0].theta, 45 * kDeg);
  EXPECT_EQ(s.points[4].scene.sigma_H, 12e6);
  EXPECT_EQ(s.points[5].seed, 2U);
  // Keys a point leaves alone keep the base scene's value (60 deg, 10/5 MPa).
  EXPECT_EQ(s.points[6].scene.prefractures[0].theta, 60 * kDeg);
  EXPECT_EQ(s.points[6].scene.sigma_H, 14e6);
  EXPECT_EQ(s.points[6].scene.sigma_h, 4e6);
  ASSERT_EQ(s.points[6].values.size(), 1U);
  EXPECT_EQ(s.points[6].values[0].axis, "stress_MPa");
}

TEST(StudyExpand, RangesLinspaceAndLogspace) {
  const Study lin = load(kHead + "[axes]\ntheta_deg = {linspace = [0, 90, 7]}\n");
  ASSERT_EQ(lin.points.size(), 7U);
  for (std::size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(lin.points[i].scene.prefractures[0].theta,
              static_cast<double>(15 * i) * kDeg) << i;
  }
  EXPECT_EQ(labels(lin, 0).back(), "90");
  const Study log = load(kHead + "[axes]\nviscosity = {logspace = [-3, 0, 4]}\n");
  ASSERT_EQ(log.points.size(), 4U);
  const double want[] = {1e-3, 1e-2, 1e-1, 1.0};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(log.points[i].scene.fluid.viscosity, want[i]);
  }
  const Study single = load(kHead + "[axes]\nalpha = {linspace = [0.3, 0.9, 1]}\n");
  ASSERT_EQ(single.points.size(), 1U);
  EXPECT_EQ(single.points[0].scene.prefractures[0].strength_ratio, 0.3);
}

TEST(StudyExpand, OverridesApplyToEveryPoint) {
  const Study s = load(kHead + "[overrides]\ninjection.duration = \"4 s\"\nK_f_GPa = 5\n"
                               "[axes]\ntheta_deg = [30, 60]\n");
  for (const auto& p : s.points) {
    EXPECT_EQ(p.scene.injection.duration, 4.0);
    EXPECT_EQ(p.scene.fluid.bulk_modulus, 5e9);
  }
}

TEST(StudyExpand, FidelityFillsOnlyWhatNoLayerSets) {
  const Study fast = load(kHead);
  const Study standard = load("[study]\nscene = \"zhou2008-lab\"\nfidelity = \"standard\"\n");
  const Study paper = load("[study]\nscene = \"zhou2008-lab\"\nfidelity = \"paper\"\n");
  const auto& f = fast.points[0].scene;
  EXPECT_NEAR(estimated_particle_count(f.specimen), 3000, 1e-6);
  EXPECT_NEAR(estimated_particle_count(standard.points[0].scene.specimen), 10000, 1e-6);
  EXPECT_NEAR(estimated_particle_count(paper.points[0].scene.specimen), 27379, 300);
  EXPECT_NEAR(paper.points[0].scene.specimen.radius_min * 1.5, 0.9e-3, 0.05e-3);
  EXPECT_EQ(f.numerics.mass_scaling, find_fidelity("fast")->mass_scaling);
  EXPECT_EQ(paper.points[0].scene.numerics.mass_scaling, 1.0);
  // Study keys win over the fidelity.
  const Study own = load(kHead + "[overrides]\nradius_min_mm = 2\nmass_scaling = 1\n");
  EXPECT_EQ(own.points[0].scene.specimen.radius_min, 0.002);
  EXPECT_EQ(own.points[0].scene.numerics.mass_scaling, 1.0);
  // The resolution follows a changed box: still ~3,000 disks.
  const Study box = load(kHead + "[overrides]\nspecimen.width_mm = 400\nspecimen.height_mm = 400\n");
  EXPECT_NEAR(estimated_particle_count(box.points[0].scene.specimen), 3000, 1e-6);
}

TEST(StudyExpand, SceneFileRelativeToStudy) {
  const auto dir = std::filesystem::temp_directory_path() / "fracmap_test_expand";
  std::filesystem::create_directories(dir / "scenes");
  std::ofstream(dir / "scenes" / "two.toml")
      << "preset = \"zhou2008-lab\"\nfidelity = \"standard\"\n"
         "[[prefracture]]\ntheta_deg = 30\n[[prefracture]]\ntheta_deg = 90\ndistance_mm = 60\n";
  std::ofstream(dir / "study.toml")
      << "[study]\nscene = \"scenes/two.toml\"\n[axes]\n\"prefracture[1].theta_deg\" = [45, 60]\n";
  const Study s = load_study(dir / "study.toml");
  ASSERT_EQ(s.points.size(), 2U);
  EXPECT_EQ(s.fidelity, "standard");  // from the scene file
  const auto& pf = s.points[1].scene.prefractures;
  ASSERT_EQ(pf.size(), 2U);
  EXPECT_EQ(pf[0].theta, 30 * kDeg);
  EXPECT_EQ(pf[0].distance, 0.04);  // entry 0 overlays the preset's pre-fracture
  EXPECT_EQ(pf[1].theta, 60 * kDeg);
  EXPECT_EQ(pf[1].distance, 0.06);
  // The scene file verbatim, for the database (schema 8); none for a preset.
  EXPECT_EQ(s.scene_text, "preset = \"zhou2008-lab\"\nfidelity = \"standard\"\n"
                          "[[prefracture]]\ntheta_deg = 30\n[[prefracture]]\ntheta_deg = 90\ndistance_mm = 60\n");
  EXPECT_EQ(load_study_text("[study]\nscene = \"zhou2008-lab\"\n", "p.toml", dir).scene_text, "");
  std::filesystem::remove_all(dir);
}

TEST(StudyExpand, EveryProblemIsReported) {
  try {
    load("[study]\nscene = \"zhou2008-lab\"\nfidelity = \"fastest\"\n[axes]\n"
         "theta_deg = [30, 400]\nbeta = [\"two\"]\nsigma_HH = [1]\n");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const auto& d = e.diagnostics();
    ASSERT_EQ(d.size(), 4U) << e.what();
    EXPECT_EQ(d[0].where.line, 3U);
    EXPECT_NE(d[0].message.find("did you mean 'fast'"), std::string::npos) << d[0].message;
    EXPECT_EQ(d[1].where.line, 5U);
    EXPECT_EQ(d[1].where.column, 18U);
    EXPECT_EQ(d[2].where.line, 6U);
    EXPECT_EQ(d[3].where.line, 7U);
    EXPECT_NE(d[3].message.find("did you mean 'sigma_H'"), std::string::npos) << d[3].message;
  }
}

TEST(StudyExpand, SceneFileIsOnePoint) {
  const Study s = load_study_text("preset = \"bonner-field\"\n[confinement]\nsigma_H_MPa = 12\n",
                                  "field.toml", ".");
  EXPECT_EQ(s.kind, InputKind::scene);
  ASSERT_EQ(s.points.size(), 1U);
  EXPECT_EQ(s.points[0].scene.sigma_H, 12e6);
  EXPECT_EQ(s.points[0].scene.sigma_h, 6.3e6);
  EXPECT_EQ(s.points[0].scene.injection.duration, 10800.0);
  EXPECT_EQ(s.fidelity, std::string(kDefaultFidelity));
}

TEST(StudyExpand, SchemaCoversEverySection) {
  // Every field is reachable from a file key and round-trips through its accessors.
  fracmap::engine::Scene s;
  s.prefractures.resize(1);
  for (const FieldSpec& f : scene_fields()) {
    EXPECT_EQ(find_field(f.key), &f);
    const Value v = f.get(s, 0);
    f.set(s, 0, v);
    EXPECT_EQ(f.get(s, 0), v) << f.key;
    EXPECT_FALSE(f.description.empty()) << f.key;
  }
  for (const Alias& a : aliases()) EXPECT_NE(find_field(a.key), nullptr) << a.alias;
}

}  // namespace
