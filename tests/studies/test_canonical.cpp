// Canonical form and run identity: equal scenes hash equal whatever the
// spelling, different scenes differ.
#include <gtest/gtest.h>

#include <charconv>
#include <cstdio>
#include <string>

#include "studies/canonical.h"
#include "studies/scene_file.h"
#include "studies/study.h"

namespace {

using namespace fracmap::study;

std::string id_of(const std::string& text) {
  const Study s = load_study_text(text, "t.toml", ".");
  EXPECT_EQ(s.points.size(), 1U);
  return s.points.at(0).run_id;
}

const std::string kHead = "[study]\nscene = \"zhou2008-lab\"\nfidelity = \"fast\"\n";

TEST(StudyCanonical, Fnv1aKnownVectors) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(StudyCanonical, ShortestRoundTripDoubles) {
  EXPECT_EQ(format_double(30.0), "30");
  EXPECT_EQ(format_double(-0.0), "0");
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(0.135), "0.135");
  for (double v : {1.0 / 3.0, 2.0725389300000003e-17, 1e300, -4.9e-324, 0.30000000000000004}) {
    const std::string s = format_double(v);
    double back = 0;
    std::from_chars(s.data(), s.data() + s.size(), back);
    EXPECT_EQ(back, v) << s;
  }
}

TEST(StudyCanonical, RunIdIncludesModelVersion) {
  const std::string c = "{\"x\":1}";
  char want[17];
  std::snprintf(want, sizeof want, "%016llx",
                static_cast<unsigned long long>(fnv1a64(std::string(model_version()) + "\n" + c)));
  EXPECT_EQ(run_id(c), want);
  EXPECT_FALSE(model_version().empty());
  EXPECT_EQ(run_id(c).size(), 16U);
}

TEST(StudyCanonical, IntegerAndFloatSpellingsHashEqual) {
  EXPECT_EQ(id_of(kHead + "[overrides]\nsigma_H_MPa = 13\n"),
            id_of(kHead + "[overrides]\nsigma_H_MPa = 13.0\n"));
  EXPECT_EQ(id_of(kHead + "[axes]\ntheta_deg = [30]\n"), id_of(kHead + "[axes]\ntheta_deg = [30.0]\n"));
}

TEST(StudyCanonical, UnitSpellingsHashEqual) {
  const std::string a = id_of(kHead + "[axes]\ntheta_deg = [30]\n");
  EXPECT_EQ(a, id_of(kHead + "[axes]\ntheta = [\"30 deg\"]\n"));
  EXPECT_EQ(a, id_of(kHead + "[axes]\n\"prefracture[0].theta_deg\" = [30]\n"));
  EXPECT_EQ(a, id_of(kHead + "[overrides]\ntheta = \"30 deg\"\n"));
  const std::string b = id_of(kHead + "[overrides]\nsigma_H = \"13 MPa\"\n");
  EXPECT_EQ(b, id_of(kHead + "[overrides]\nsigma_H = 13e6\n"));
  EXPECT_EQ(b, id_of(kHead + "[overrides]\nconfinement.sigma_H_MPa = 13\n"));
  EXPECT_EQ(b, id_of(kHead + "[axes]\nstress_MPa = [{sigma_H = 13}]\n"));
}

TEST(StudyCanonical, KeyOrderDoesNotMatter) {
  EXPECT_EQ(id_of(kHead + "[overrides]\nsigma_H_MPa = 13\nalpha = 0.4\nfluid.viscosity = 0.1\n"),
            id_of(kHead + "[overrides]\nfluid.viscosity = 0.1\nalpha = 0.4\nsigma_H_MPa = 13\n"));
  const Study x = load_study_text(
      kHead + "[axes]\nstress_MPa = [{sigma_H = 13, sigma_h = 3}]\n", "t.toml", ".");
  const Study y = load_study_text(
      kHead + "[axes]\nstress_MPa = [{sigma_h = 3, sigma_H = 13}]\n", "t.toml", ".");
  EXPECT_EQ(x.points[0].run_id, y.points[0].run_id);
}

TEST(StudyCanonical, DifferentValuesHashDifferent) {
  const std::string base = id_of(kHead);
  EXPECT_NE(base, id_of(kHead + "[overrides]\nsigma_H_MPa = 13\n"));
  EXPECT_NE(base, id_of(kHead + "[overrides]\ntheta_deg = 31\n"));
  EXPECT_NE(base, id_of(kHead + "[overrides]\noutputs.energy = false\n"));
  EXPECT_NE(base, id_of("[study]\nscene = \"zhou2008-lab\"\nfidelity = \"standard\"\n"));
  EXPECT_NE(base, id_of(kHead + "seeds = [2]\n"));
}

// A key added after runs were stored stays out of the canonical form at its
// default, so those runs keep their ids; any other value is identity.
TEST(StudyCanonical, ALaterKeyAtItsDefaultIsLeftOut) {
  const fracmap::engine::Scene s = load_scene_text("preset = \"zhou2008-lab\"\n", "s.toml", "fast");
  EXPECT_EQ(canonical_json(s, "fast").find("tensile_factor"), std::string::npos);
  const std::string base = id_of(kHead);
  EXPECT_EQ(base, id_of(kHead + "[overrides]\n\"prefracture.tensile_factor\" = 1\n"));
  EXPECT_NE(base, id_of(kHead + "[overrides]\n\"prefracture.tensile_factor\" = 2\n"));
  fracmap::engine::Scene t = s;
  t.prefractures.at(0).tensile_factor = 2.0;
  EXPECT_NE(canonical_json(t, "fast").find("\"tensile_factor\":2"), std::string::npos);
}

TEST(StudyCanonical, NameAndThreadsAreNotIdentity) {
  const std::string base = id_of(kHead);
  EXPECT_EQ(base, id_of(kHead + "name = \"other\"\n"));
  EXPECT_EQ(base, id_of(kHead + "[overrides]\nthreads = 8\n"));
}

// The grading keys (decision 0036) enter the canonical form only on a
// graded specimen: a uniform scene's run id predates them, whatever the
// other grading keys say.
TEST(StudyCanonical, GradingIsIdentityOnlyWhenGraded) {
  const std::string base = id_of(kHead);
  EXPECT_EQ(base, id_of(kHead + "[overrides]\n\"specimen.grading\" = 1\n"));
  EXPECT_EQ(base, id_of(kHead + "[overrides]\n\"specimen.grading_margin\" = 3\n"));
  const std::string graded = id_of(kHead + "[overrides]\n\"specimen.grading\" = 4\n");
  EXPECT_NE(base, graded);
  EXPECT_NE(graded, id_of(kHead + "[overrides]\n\"specimen.grading\" = 4\n\"specimen.grading_margin\" = 1\n"));
  const fracmap::engine::Scene u = load_scene_text("preset = \"zhou2008-lab\"\n", "s.toml", "fast");
  EXPECT_EQ(canonical_json(u, "fast").find("grading"), std::string::npos);
  const fracmap::engine::Scene g =
      load_scene_text("preset = \"zhou2008-lab\"\n[specimen]\ngrading = 4\n", "s.toml", "fast");
  EXPECT_NE(canonical_json(g, "fast").find("\"grading\":4"), std::string::npos);
  EXPECT_NE(canonical_json(g, "fast").find("\"grading_transition\":0.04"), std::string::npos);
}

// A field added after runs were stored (decision 0037) is identity only
// when set: at its default the canonical JSON, so every stored run id, is
// what it was before the field existed.
TEST(StudyCanonical, AbsorbingWallsAreIdentityOnlyWhenSet) {
  const std::string base = id_of(kHead);
  EXPECT_EQ(base, id_of(kHead + "[overrides]\nconfinement.absorbing_walls = false\n"));
  EXPECT_NE(base, id_of(kHead + "[overrides]\nconfinement.absorbing_walls = true\n"));
  fracmap::engine::Scene s = load_scene_text("preset = \"bonner-field\"\n", "s.toml", "fast");
  EXPECT_EQ(canonical_json(s, "fast").find("absorbing_walls"), std::string::npos);
  s.absorbing_walls = true;
  EXPECT_NE(canonical_json(s, "fast").find("\"absorbing_walls\":true"), std::string::npos);
}

TEST(StudyCanonical, SortedNestedJsonWithDatabasePaths) {
  const fracmap::engine::Scene s = load_scene_text("preset = \"zhou2008-lab\"\n", "s.toml", "fast");
  const std::string j = canonical_json(s, "fast");
  EXPECT_EQ(j.front(), '{');
  EXPECT_EQ(j.find(' '), std::string::npos);  // compact
  // Top-level keys in sorted order.
  const auto borehole = j.find("\"borehole_radius\":");
  const auto fidelity = j.find("\"fidelity\":\"fast\"");
  const auto material = j.find("\"material\":{");
  const auto prefractures = j.find("\"prefractures\":[{");
  const auto sigma_H = j.find("\"sigma_H\":");
  const auto specimen = j.find("\"specimen\":{");
  ASSERT_NE(borehole, std::string::npos);
  ASSERT_NE(prefractures, std::string::npos);
  EXPECT_LT(borehole, fidelity);
  EXPECT_LT(fidelity, material);
  EXPECT_LT(material, prefractures);
  EXPECT_LT(prefractures, sigma_H);
  EXPECT_LT(sigma_H, specimen);
  EXPECT_NE(j.find("\"seed\":1"), std::string::npos);
  EXPECT_NE(j.find("\"aperture_ratio\":2,"), std::string::npos);
  EXPECT_EQ(j.find("threads"), std::string::npos);
  EXPECT_EQ(j.find("zhou2008"), std::string::npos);  // the name is not identity
}

TEST(StudyCanonical, PresetAndEquivalentSceneFileShareRunIds) {
  const Study a = load_study_text(kHead, "t.toml", ".");
  const Study b = load_study_text("preset = \"zhou2008-lab\"\nfidelity = \"fast\"\n", "scene.toml", ".");
  EXPECT_EQ(b.kind, InputKind::scene);
  EXPECT_EQ(a.points[0].run_id, b.points[0].run_id);
}

}  // namespace
