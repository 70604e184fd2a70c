// Energy conservation, time-step health and thread determinism.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "engine/genesis.h"
#include "engine/world.h"
#include "tests/engine/pair_material.h"

namespace fe = fracmap::engine;

namespace {

// Bonds here are given infinite strengths.
fe::Material unbreakable() { return fe::testing::pair_material(); }

// Two disks 1% of a radius apart, glued by a bond, walls removed.
void bonded_pair(fe::World& w, double r) {
  w.particles.add(0.0, 0.0, r);
  w.particles.add(2.02 * r, 0.0, r);
  w.update_masses();
  w.walls.active = {0, 0, 0, 0};
  w.configure_walls();
  double inf = std::numeric_limits<double>::infinity();
  w.add_bond(0, 1, inf, inf);
}

}  // namespace

TEST(Energy, TwoBondedDisksWithoutDampingConserveEnergy) {
  fe::WorldSettings s;
  s.damping = 0.0;
  fe::World w(unbreakable(), s);
  bonded_pair(w, 1e-3);
  // Stretching, shearing and spinning at once; amplitudes stay far below the
  // 20 um gap, so only the bond acts. The spin couples the modes
  // geometrically; that error is of higher order in the amplitude.
  w.particles.vx[0] = -0.01;
  w.particles.vx[1] = 0.01;
  w.particles.vy[1] = 0.002;
  w.particles.omega[0] = 1.0;
  w.reset_energy();
  const double e0 = w.energy.stored_and_lost();
  ASSERT_GT(e0, 0.0);
  double worst = 0.0;
  for (int block = 0; block < 100; ++block) {
    w.run(1000);
    w.evaluate_energy();
    double e = w.energy.strain_bonds + w.energy.kinetic + w.energy.strain_contacts;
    worst = std::max(worst, std::fabs(e - e0) / e0);
  }
  EXPECT_EQ(w.steps, 100000u);
  EXPECT_TRUE(w.health.ok());
  EXPECT_GT(w.energy.strain_bonds, 0.0);
  EXPECT_LT(worst, 1e-6) << "largest relative energy deviation";
  EXPECT_LT(w.energy.relative_error(), 1e-6);
  EXPECT_LT(w.check_energy_balance(1e-6, 1e-3), 1e-6);
  EXPECT_EQ(w.health.energy_warnings, 0u);
  EXPECT_TRUE(w.health.ok());
}

TEST(Health, RunForcedAboveCriticalStepStopsWithStatus) {
  fe::WorldSettings s;
  s.damping = 0.0;
  fe::World probe(unbreakable(), s);
  bonded_pair(probe, 1e-3);
  probe.step();
  const double critical = probe.critical_dt;
  ASSERT_GT(critical, 0.0);

  s.fixed_timestep = 3.0 * critical;
  fe::World w(unbreakable(), s);
  bonded_pair(w, 1e-3);
  w.particles.vx[1] = 0.01;
  std::uint64_t done = w.run(1000);
  EXPECT_LT(done, 1000u);
  EXPECT_EQ(w.health.status, fe::RunStatus::timestep_above_critical);
  EXPECT_EQ(w.health.failed_step, 0u);
  EXPECT_NEAR(w.health.failed_value, 3.0, 1e-9);  // dt / critical
  for (double x : w.particles.x) EXPECT_TRUE(std::isfinite(x));
  EXPECT_EQ(fe::to_string(w.health.status), "timestep_above_critical");
}

TEST(Health, StepBelowCriticalRunsClean) {
  fe::WorldSettings s;
  s.damping = 0.0;
  fe::World probe(unbreakable(), s);
  bonded_pair(probe, 1e-3);
  probe.step();
  s.fixed_timestep = 0.9 * probe.critical_dt;
  fe::World w(unbreakable(), s);
  bonded_pair(w, 1e-3);
  w.particles.vx[1] = 0.01;
  EXPECT_EQ(w.run(10000), 10000u);
  EXPECT_TRUE(w.health.ok());
}

namespace {

fe::Specimen small_specimen(int threads) {
  fe::Material m;
  m.contact_modulus = 4e9;
  m.bond_modulus = 4e9;
  m.bond_tensile_mean = 4e6;
  m.bond_tensile_std = 1e6;
  m.bond_shear_mean = 6e6;
  m.bond_shear_std = 1.5e6;
  fe::SpecimenSpec spec;
  spec.width = 0.04;
  spec.height = 0.04;
  spec.radius_min = 0.5e-3;
  spec.seed = 7;
  fe::GenesisOptions o;
  o.threads = threads;
  o.grain = 64;
  return fe::make_specimen(m, spec, o);
}

std::uint64_t compress_and_hash(const fe::Specimen& sp, int threads, std::size_t* cracks) {
  fe::WorldSettings s;
  s.threads = threads;
  s.grain = 64;
  s.damping = 0.05;
  auto w = fe::make_world(sp, s);
  for (std::size_t k : {std::size_t{fe::kBottom}, std::size_t{fe::kTop}}) {
    w->walls.mode[k] = fe::WallMode::velocity;
    w->walls.set_inward_velocity(k, 0.5);
  }
  w->walls.mode[fe::kLeft] = w->walls.mode[fe::kRight] = fe::WallMode::servo;
  w->walls.target[fe::kLeft] = w->walls.target[fe::kRight] = 1e6;
  w->run(3000);
  EXPECT_TRUE(w->health.ok()) << fe::to_string(w->health.status);
  *cracks = w->cracks.size();
  return w->state_hash();
}

}  // namespace

TEST(Determinism, GenesisAndBreakageGiveSameBitsAtOneTwoAndFourThreads) {
  fe::Specimen one = small_specimen(1);
  fe::Specimen two = small_specimen(2);
  ASSERT_GT(one.particle_count(), 500u);
  EXPECT_EQ(fe::to_bytes(one), fe::to_bytes(two));
  std::size_t c1 = 0, c2 = 0, c4 = 0;
  std::uint64_t h1 = compress_and_hash(one, 1, &c1);
  std::uint64_t h2 = compress_and_hash(one, 2, &c2);
  std::uint64_t h4 = compress_and_hash(one, 4, &c4);
  EXPECT_GT(c1, 10u) << "the run must break bonds";
  EXPECT_EQ(c1, c2);
  EXPECT_EQ(c1, c4);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(h1, h4);
}
