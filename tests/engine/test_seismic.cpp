// Induced seismicity (PHYSICS.md 3): clustering of bond breaks into events,
// moment tensors from contact-force changes, source types and magnitudes.
// Moments are per metre of thickness (2D).
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "engine/genesis.h"
#include "engine/seismic.h"

namespace fe = fracmap::engine;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A small bonded specimen (30 mm box, ~200 grains), made once.
const fe::Specimen& specimen() {
  static const fe::Specimen s = [] {
    fe::Material m;
    fe::SpecimenSpec spec;
    spec.width = 0.03;
    spec.height = 0.03;
    spec.radius_min = 0.75e-3;
    spec.seed = 3;
    return fe::make_specimen(m, spec);
  }();
  return s;
}

// The specimen at rest between fixed walls, every bond unbreakable.
std::unique_ptr<fe::World> quiet_world() {
  fe::WorldSettings ws;
  ws.damping = 0.7;
  auto w = fe::make_world(specimen(), ws);
  for (std::size_t k = 0; k < w->bonds.size(); ++k) {
    w->bonds.tensile_strength[k] = w->bonds.shear_strength[k] = kInf;
  }
  fe::run_to_equilibrium(*w, 1e-4, 1.0, 20000, 100);
  w->freeze();
  return w;
}

// Intact bond whose contact point is nearest to (x, y), skipping `not_a`.
std::size_t bond_near(const fe::World& w, double x, double y, std::size_t not_a = SIZE_MAX) {
  std::size_t best = SIZE_MAX;
  double best_d = kInf;
  const fe::Particles& p = w.particles;
  for (std::size_t k = 0; k < w.bonds.size(); ++k) {
    if (!w.bonds.intact[k] || k == not_a) continue;
    std::uint32_t i = w.bonds.a[k], j = w.bonds.b[k];
    double mx = 0.5 * (p.x[i] + p.x[j]), my = 0.5 * (p.y[i] + p.y[j]);
    double d = std::hypot(mx - x, my - y);
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  return best;
}

// Puts bond k in tension (force pulling its particles together), lets the
// surroundings take up the self-stress, then leaves it to break in tension
// at the next step. Damping is lowered so that the break radiates.
void pretension(fe::World& w, const std::vector<std::size_t>& bonds, double stress) {
  for (std::size_t k : bonds) w.bonds.fn[k] = -stress * 2.0 * w.bonds.radius[k] * w.settings.thickness;
  fe::run_to_equilibrium(w, 1e-5, 1.0, 20000, 100);
  w.freeze();
  for (std::size_t k : bonds) {
    ASSERT_LT(w.bonds.fn[k], 0.0) << "bond still in tension after relaxation";
    w.bonds.tensile_strength[k] = 1.0;  // Pa: below its stress, breaks at the next step
  }
  w.settings.damping = 0.02;
}

std::vector<fe::SeismicEvent> track(fe::World& w, std::uint64_t steps,
                                    const fe::SeismicSettings& settings = {}) {
  fe::SeismicTracker tracker(settings);
  tracker.begin(w);
  for (std::uint64_t s = 0; s < steps; ++s) {
    w.step();
    tracker.observe(w);
  }
  EXPECT_TRUE(w.health.ok()) << fe::to_string(w.health.status);
  return tracker.finish();
}

}  // namespace

TEST(Seismic, ScalarMomentAndMagnitudeOfKnownTensors) {
  // Pure double couple of 1e9 N*m (per metre): Mw = 0 exactly.
  EXPECT_DOUBLE_EQ(fe::scalar_moment(1e9, 0.0, -1e9), 1e9);
  EXPECT_DOUBLE_EQ(fe::scalar_moment(0.0, 1e9, 0.0), 1e9);
  EXPECT_NEAR(fe::moment_magnitude(1e9), 0.0, 1e-12);
  EXPECT_NEAR(fe::moment_magnitude(1e3), -4.0, 1e-12);
  // A general tensor against its eigenvalues from Eigen.
  const double m11 = 3.7e4, m12 = -1.2e4, m22 = 0.8e4;
  Eigen::Matrix2d m;
  m << m11, m12, m12, m22;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(m);
  const double l1 = es.eigenvalues()(0), l2 = es.eigenvalues()(1);
  const double m0 = std::sqrt((l1 * l1 + l2 * l2) / 2.0);
  EXPECT_NEAR(fe::scalar_moment(m11, m12, m22), m0, 1e-9 * m0);
  EXPECT_NEAR(fe::moment_magnitude(fe::scalar_moment(m11, m12, m22)),
              2.0 / 3.0 * std::log10(m0) - 6.0, 1e-12);
  EXPECT_TRUE(std::isinf(fe::moment_magnitude(0.0)));
  // Source types by the isotropic ratio.
  EXPECT_EQ(fe::source_type(1e6, 0.0, -1e6, 0.3), fe::SourceType::shear);
  EXPECT_EQ(fe::source_type(3e6, 0.0, 1e6, 0.3), fe::SourceType::explosive);   // tensile crack
  EXPECT_EQ(fe::source_type(-3e6, 0.0, -1e6, 0.3), fe::SourceType::implosive);
  EXPECT_NEAR(fe::isotropic_ratio(3.0, 0.0, 1.0), 2.0 / 3.0, 1e-12);  // tensile crack, lambda = mu
  EXPECT_NEAR(fe::isotropic_ratio(0.0, 5.0, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(fe::isotropic_ratio(2.0, 0.0, 2.0), 1.0, 1e-12);
  EXPECT_EQ(fe::source_type(3e6, 0.0, 1e6, 0.95), fe::SourceType::shear);  // threshold is a setting
}

TEST(Seismic, ShearWaveSpeedEstimateIsNearTheMeasuredModulus) {
  auto w = quiet_world();
  // Default material: E_c = E_b = 4 GPa, kappa 2.5, rho 2650.
  const double c = fe::estimate_shear_wave_speed(*w);
  EXPECT_GT(c, 800.0);
  EXPECT_LT(c, 1500.0);
  fe::SeismicSettings given;
  given.shear_wave_speed = 2000.0;
  fe::SeismicTracker t(given);
  t.begin(*w);
  EXPECT_DOUBLE_EQ(t.shear_wave_speed(), 2000.0);
  EXPECT_GT(t.cluster_radius(), 3.0 * 2.0 * 0.75e-3);
}

TEST(Seismic, OneBondBrokenInTensionGivesOneExplosiveEvent) {
  auto w = quiet_world();
  const fe::Specimen& s = specimen();
  const double cx = 0.5 * (s.walls[0] + s.walls[1]), cy = 0.5 * (s.walls[2] + s.walls[3]);
  std::size_t k = bond_near(*w, cx, cy);
  ASSERT_NE(k, SIZE_MAX);
  pretension(*w, {k}, 5e6);
  const std::size_t before = w->cracks.size();
  auto events = track(*w, 400);
  ASSERT_EQ(w->cracks.size(), before + 1);
  EXPECT_EQ(w->cracks.back().type, fe::CrackType::tensile);
  ASSERT_EQ(events.size(), 1u);
  const fe::SeismicEvent& e = events[0];
  EXPECT_EQ(e.cracks_tensile, 1u);
  EXPECT_EQ(e.cracks_shear, 0u);
  EXPECT_EQ(e.source_particles, 2u);
  EXPECT_NEAR(e.x, w->cracks.back().x, 1e-12);
  EXPECT_GT(e.m11 + e.m22, 0.0) << "positive trace";
  EXPECT_GT(e.m0, 0.0);
  EXPECT_EQ(e.type, fe::SourceType::explosive) << fe::isotropic_ratio(e.m11, e.m12, e.m22);
  EXPECT_NEAR(e.mw, 2.0 / 3.0 * std::log10(e.m0) - 6.0, 1e-12);
  EXPECT_GT(e.duration, 0.0);
  EXPECT_GE(e.peak_time, e.time);
  EXPECT_LE(e.peak_time, e.time + e.duration + 2.0 * w->dt);
}

TEST(Seismic, TwoFarApartBreaksGiveTwoEventsTwoAdjacentGiveOne) {
  const fe::Specimen& s = specimen();
  const double cy = 0.5 * (s.walls[2] + s.walls[3]);
  const double x0 = s.walls[0], width = s.walls[1] - s.walls[0];
  {
    auto w = quiet_world();
    std::size_t k1 = bond_near(*w, x0 + 0.2 * width, cy);
    std::size_t k2 = bond_near(*w, x0 + 0.8 * width, cy);
    fe::SeismicTracker probe;
    probe.begin(*w);
    const fe::Particles& p = w->particles;
    double gap = std::hypot(p.x[w->bonds.a[k1]] - p.x[w->bonds.a[k2]], p.y[w->bonds.a[k1]] - p.y[w->bonds.a[k2]]);
    ASSERT_GT(gap, 2.0 * probe.cluster_radius()) << "the two bonds must be far apart";
    pretension(*w, {k1, k2}, 5e6);
    const std::size_t before = w->cracks.size();
    auto events = track(*w, 400);
    ASSERT_EQ(w->cracks.size(), before + 2);
    EXPECT_EQ(w->cracks[before].time, w->cracks[before + 1].time) << "simultaneous";
    ASSERT_EQ(events.size(), 2u);
    for (const fe::SeismicEvent& e : events) {
      EXPECT_EQ(e.cracks(), 1u);
      EXPECT_EQ(e.type, fe::SourceType::explosive);
    }
  }
  {
    auto w = quiet_world();
    std::size_t k1 = bond_near(*w, x0 + 0.5 * width, cy);
    const fe::Particles& p = w->particles;
    const double mx = 0.5 * (p.x[w->bonds.a[k1]] + p.x[w->bonds.b[k1]]);
    const double my = 0.5 * (p.y[w->bonds.a[k1]] + p.y[w->bonds.b[k1]]);
    std::size_t k2 = bond_near(*w, mx, my, k1);  // the neighbouring bond
    pretension(*w, {k1, k2}, 5e6);
    const std::size_t before = w->cracks.size();
    auto events = track(*w, 400);
    ASSERT_EQ(w->cracks.size(), before + 2);
    EXPECT_EQ(w->cracks[before].time, w->cracks[before + 1].time) << "simultaneous";
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].cracks_tensile, 2u);
    EXPECT_GE(events[0].source_particles, 3u);
    EXPECT_GT(events[0].m11 + events[0].m22, 0.0);
    EXPECT_EQ(events[0].type, fe::SourceType::explosive);
  }
}

// A horizontal pre-cut plane: the bonds across it are cut, except bridges
// within 20 degrees of its normal, glued in place (zero force) and weak in
// shear. The top and bottom strips shear it at constant gap (simple shear,
// top moving +x). Every break is a shear crack; the events carry the double
// couple of that slip (M12 > 0) and most are shear sources. (Bridges also
// release some normal force and the sliding grains dilate, so not all are.)
TEST(Seismic, PreCutPlaneShearedGivesShearEvents) {
  fe::Material m;
  fe::SpecimenSpec spec;
  spec.width = 0.06;
  spec.height = 0.03;
  spec.radius_min = 0.75e-3;
  spec.seed = 1;
  fe::Specimen s = fe::make_specimen(m, spec);
  fe::WorldSettings ws;
  ws.damping = 0.7;
  auto w = fe::make_world(s, ws);
  fe::Particles& p = w->particles;
  fe::Bonds& bd = w->bonds;
  for (std::size_t k = 0; k < bd.size(); ++k) bd.tensile_strength[k] = bd.shear_strength[k] = kInf;
  fe::run_to_equilibrium(*w, 1e-4, 1.0, 20000, 100);
  const double cy = 0.5 * (s.walls[2] + s.walls[3]);
  std::vector<std::size_t> bridges;
  for (std::size_t k = 0; k < bd.size(); ++k) {
    std::uint32_t i = bd.a[k], j = bd.b[k];
    if ((p.y[i] - cy) * (p.y[j] - cy) >= 0.0) continue;
    double tilt = std::atan2(std::fabs(p.x[j] - p.x[i]), std::fabs(p.y[j] - p.y[i]));
    if (tilt <= 20.0 * M_PI / 180.0) {
      bridges.push_back(k);
    } else {
      bd.intact[k] = 0;
      bd.fn[k] = bd.fs[k] = bd.m[k] = 0.0;
      bd.load[k] = {};
    }
  }
  ASSERT_GE(bridges.size(), 6u);
  const double band = 2.0 * w->max_radius();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] > s.walls[3] - band || p.y[i] < s.walls[2] + band) p.fixed[i] = 1;
  }
  w->walls.active = {0, 0, 0, 0};
  w->invalidate();
  w->freeze();
  fe::run_to_equilibrium(*w, 1e-4, 1.0, 20000, 100);
  w->freeze();
  for (std::size_t k : bridges) {
    bd.fn[k] = bd.fs[k] = bd.m[k] = 0.0;
    bd.shear_strength[k] = 2e6;
  }
  const double v = 0.05;  // m/s, relative velocity of the strips
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i]) p.vx[i] = p.y[i] > cy ? 0.5 * v : -0.5 * v;
  }
  w->settings.damping = 0.05;
  const std::size_t before = w->cracks.size();
  fe::SeismicTracker tracker;
  tracker.begin(*w);
  for (int step = 0; step < 20000 && w->cracks.size() < before + bridges.size(); ++step) {
    w->step();
    tracker.observe(*w);
  }
  for (int step = 0; step < 300; ++step) {
    w->step();
    tracker.observe(*w);
  }
  ASSERT_TRUE(w->health.ok());
  std::vector<fe::SeismicEvent> events = tracker.finish();
  ASSERT_GT(w->cracks.size(), before + 5);
  for (std::size_t c = before; c < w->cracks.size(); ++c) EXPECT_EQ(w->cracks[c].type, fe::CrackType::shear);
  ASSERT_GE(events.size(), 4u);
  std::size_t shear = 0, slip_sense = 0, cracks = 0;
  for (const fe::SeismicEvent& e : events) {
    shear += e.type == fe::SourceType::shear;
    slip_sense += e.m12 > 0.0;
    cracks += e.cracks();
    EXPECT_EQ(e.cracks_tensile, 0u);
  }
  EXPECT_EQ(cracks, w->cracks.size() - before) << "every crack belongs to one event";
  EXPECT_EQ(slip_sense, events.size()) << "double couple of the imposed slip";
  EXPECT_GE(2 * shear, events.size()) << shear << " shear events of " << events.size();
}
