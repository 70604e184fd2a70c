// Plane-strain (KGD) hydraulic fracture against PHYSICS.md section 6: in
// the fast laboratory block without pre-fracture, the half-length of the
// hydraulic fracture grows as the solution of the regime its inputs select.
// E', nu and K_IC come from the model's own lab tests (elastic compression
// and notched direct tension) on the run's specimen, so nothing is fitted
// to the run. The model's open fractures carry no viscous pressure drop
// (PHYSICS.md 2: infinite conductance), so only the toughness regime is
// within its reach; the scene's inputs select it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "engine/genesis.h"
#include "engine/labtest.h"
#include "engine/simulation.h"
#include "studies/scene_file.h"

namespace fracmap {
namespace {

struct Toughness {
  double plane_modulus;  // Pa, E' = E/(1 - nu^2)
  double k_ic;           // Pa m^1/2
};

// Elastic compression and notched direct tension (notch half-length 0.2 W,
// the size of the fracture measured below) on the specimen the run uses.
// The notched test holds sigma_H on the faces parallel to the notch, as
// the fracture sees it: the bonded-particle toughness grows with that
// compression (1.89 -> 2.14 MPa m^1/2 from 0 to 8 MPa on the fast box).
Toughness model_toughness(const engine::Specimen& s, double parallel_stress) {
  engine::LabOptions elastic;
  elastic.elastic_strain = engine::kElasticStrain;
  engine::UniaxialResult u = engine::uniaxial_test(s, elastic);
  engine::LabOptions notched;
  notched.notch_half_length = 0.2 * s.spec.width;
  notched.lateral_stress = parallel_stress;
  engine::TensileResult t = engine::direct_tension_test(s, notched);
  EXPECT_EQ(u.status, engine::RunStatus::ok);
  EXPECT_EQ(t.status, engine::RunStatus::ok);
  double nu = u.poisson_ratio;
  return {u.youngs_modulus / (1.0 - nu * nu), t.fracture_toughness};
}

// Half-length of the fracture at injected time t: per wing, the farthest
// crack from the borehole centre along x; the two wings averaged.
double half_length(const engine::SimulationResult& r, double cx, double t) {
  double right = 0.0, left = 0.0;
  for (const engine::Crack& c : r.cracks) {
    double tc = c.time - r.injection_start;
    if (tc <= 0.0 || tc > t) continue;
    if (c.x > cx) right = std::max(right, c.x - cx);
    else left = std::max(left, cx - c.x);
  }
  return 0.5 * (left + right);
}

// Borehole pressure at injected time t (the last sample at or before t).
double pressure_at(const engine::SimulationResult& r, double t) {
  double p = 0.0;
  for (const engine::TimeSample& s : r.timeseries) {
    if (s.time > t) break;
    p = s.injection_pressure;
  }
  return p;
}

TEST(Kgd, ToughnessRegimeHalfLengthFollowsThePlaneStrainSolution) {
  engine::Scene scene = study::load_scene_file(FRACMAP_KGD_SCENE);
  ASSERT_TRUE(scene.prefractures.empty());
  engine::Specimen specimen = engine::make_specimen(scene.material, scene.specimen, {});
  const Toughness m = model_toughness(specimen, scene.sigma_H);
  const double q0 = scene.injection.rate;  // m^2/s, both wings
  const double mu_prime = 12.0 * scene.fluid.viscosity;
  const double k_prime = 4.0 * std::sqrt(2.0 / std::numbers::pi) * m.k_ic;
  // Regime number of the inputs (PHYSICS.md 6): toughness above ~3-4.
  const double regime = k_prime / std::pow(std::pow(m.plane_modulus, 3) * mu_prime * q0, 0.25);
  std::printf("E' %.4g GPa, K_IC %.4g MPa m^1/2, regime number K %.3g\n", m.plane_modulus / 1e9,
              m.k_ic / 1e6, regime);
  ASSERT_GT(regime, 4.0) << "the scene must select the toughness regime";

  const double cx = 0.5 * (specimen.walls[engine::kLeft] + specimen.walls[engine::kRight]);
  engine::SimulationResult r = engine::simulate(scene, specimen);
  ASSERT_EQ(r.status, engine::RunStatus::ok) << r.reason;

  // Window: from twice the borehole radius (the hole's own breakdown
  // transient is over) to a third of the half-box (free of the walls).
  const double half_box = 0.5 * scene.specimen.width;
  const double l_lo = 2.0 * scene.borehole_radius, l_hi = half_box / 3.0;
  const double duration = scene.injection.duration;
  std::vector<double> lt, ll;
  double ratio_min = 1e300, ratio_max = 0.0;
  for (int k = 1; k <= 48; ++k) {
    double t = duration * k / 48.0;
    double l = half_length(r, cx, t);
    double l_kgd = 0.9324 * std::pow(m.plane_modulus * q0 * t / k_prime, 2.0 / 3.0);
    double p_kgd = 0.1831 * std::cbrt(std::pow(k_prime, 4) / (m.plane_modulus * q0 * t));
    std::printf("t %6.3f s  l %7.2f mm  KGD %7.2f mm  net pressure %6.3f MPa  KGD %6.3f MPa\n", t,
                l * 1e3, l_kgd * 1e3, (pressure_at(r, t) - scene.sigma_h) / 1e6, p_kgd / 1e6);
    if (l < l_lo || l > l_hi) continue;
    lt.push_back(std::log(t));
    ll.push_back(std::log(l));
    ratio_min = std::min(ratio_min, l / l_kgd);
    ratio_max = std::max(ratio_max, l / l_kgd);
  }
  ASSERT_GE(lt.size(), 6u) << "too few samples inside the fit window";
  ASSERT_GT(std::exp(lt.back() - lt.front()), 2.0) << "the window spans too short a time";
  const double exponent = engine::fit_slope(lt, ll);
  std::printf("exponent %.3f over %zu samples, l/l_KGD in [%.3f, %.3f]\n", exponent, lt.size(),
              ratio_min, ratio_max);
  EXPECT_NEAR(exponent, 2.0 / 3.0, 0.15);
  EXPECT_GT(ratio_min, 1.0 / 1.5);
  EXPECT_LT(ratio_max, 1.5);
}

}  // namespace
}  // namespace fracmap
