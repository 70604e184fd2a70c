// Absorbing walls (walls.h, decision 0037): a P-pulse meeting a servo wall
// comes back below the level stated in the decision when the wall absorbs;
// absorbing walls still hold the confinement; the dashpots' work closes the
// energy balance; the bits do not depend on the thread count.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "engine/genesis.h"
#include "engine/seismic.h"
#include "engine/world.h"

namespace fe = fracmap::engine;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

fe::Material column_material() {
  fe::Material m;
  m.contact_modulus = 6e9;
  m.bond_modulus = 6e9;
  m.stiffness_ratio = m.bond_stiffness_ratio = 2.0;
  return m;
}

// The 20 mm x 100 mm column of tests/engine/test_wave.cpp, made once.
const fe::Specimen& column() {
  static const fe::Specimen s = [] {
    fe::SpecimenSpec spec;
    spec.width = 0.02;
    spec.height = 0.1;
    spec.radius_min = 0.5e-3;
    spec.seed = 11;
    return fe::make_specimen(column_material(), spec);
  }();
  return s;
}

void unbreakable(fe::World& w) {
  for (std::size_t k = 0; k < w.bonds.size(); ++k) {
    w.bonds.tensile_strength[k] = w.bonds.shear_strength[k] = kInf;
  }
}

struct Reflection {
  double incident = 0.0;   // m/s, the incident pulse's peak at the sensor
  double reflected = 0.0;  // m/s, the largest |velocity| that comes back
  double top_stress_error = 0.0;  // relative, the top wall's stress after the echo
};

// The column at rest, its top wall a servo holding the column's stress
// (absorbing or not), the bottom platen giving a smooth upward velocity
// pulse; no local damping. The sensor is a band at mid-height: the incident
// pulse passes it by 0.75 H/c, the wave the top sends back passes it from
// 1.5 H/c to 1.75 H/c, and the platen's echo of that returns at 2.5 H/c.
// Windows split at 1.1 and 2.1 H/c of the estimated speed, so the speed
// may be off by 17 % either way.
Reflection pulse_against_top(bool absorbing) {
  fe::WorldSettings ws;
  ws.damping = 0.7;
  auto w = fe::make_world(column(), ws);
  unbreakable(*w);
  fe::run_to_equilibrium(*w, 1e-4, 1.0, 40000, 100);
  w->freeze();
  w->settings.damping = 0.0;
  w->walls.mode[fe::kTop] = fe::WallMode::servo;
  w->walls.target[fe::kTop] = w->walls.stress(fe::kTop, w->settings.thickness);
  if (absorbing) w->set_absorbing_walls({0, 0, 0, 1});
  const double c = fe::estimate_wave_speeds(*w).p;
  const double y0 = w->walls.pos[fe::kBottom], height = w->walls.pos[fe::kTop] - y0;
  const double band = 2.0 * w->max_radius();
  std::vector<std::uint32_t> sensor;
  for (std::size_t i = 0; i < w->particles.size(); ++i) {
    if (std::fabs(w->particles.y[i] - (y0 + 0.5 * height)) < band) {
      sensor.push_back(static_cast<std::uint32_t>(i));
    }
  }
  w->walls.mode[fe::kBottom] = fe::WallMode::velocity;
  const double v0 = 0.05;                  // m/s, pulse peak
  const double pulse = 0.25 * height / c;  // s
  const double transit = height / c;
  const double start = w->time;
  Reflection out;
  while (w->time - start < 2.1 * transit) {
    double tau = w->time - start;
    w->walls.set_inward_velocity(fe::kBottom, tau < pulse ? v0 * std::sin(M_PI * tau / pulse) : 0.0);
    w->step();
    double mean = 0.0;
    for (std::uint32_t i : sensor) mean += w->particles.vy[i];
    mean /= static_cast<double>(sensor.size());
    if (w->time - start < 1.1 * transit) {
      out.incident = std::max(out.incident, mean);
    } else {
      out.reflected = std::max(out.reflected, std::fabs(mean));
    }
  }
  EXPECT_TRUE(w->health.ok());
  const double target = w->walls.target[fe::kTop];
  out.top_stress_error = std::fabs(w->walls.stress(fe::kTop, w->settings.thickness) - target) / target;
  return out;
}

}  // namespace

TEST(AbsorbingWalls, PPulseComesBackFromAnAbsorbingServoWallBelowTheStatedLevel) {
  const Reflection servo = pulse_against_top(false);
  const Reflection absorbing = pulse_against_top(true);
  ASSERT_GT(servo.incident, 0.3 * 0.05);
  ASSERT_GT(absorbing.incident, 0.3 * 0.05);
  const double r_servo = servo.reflected / servo.incident;
  const double r_absorbing = absorbing.reflected / absorbing.incident;
  RecordProperty("reflection_servo", std::to_string(r_servo));
  RecordProperty("reflection_absorbing", std::to_string(r_absorbing));
  // The level of decision 0037, stated before measuring: 0.25.
  EXPECT_LT(r_absorbing, 0.25) << "servo wall " << r_servo << ", absorbing " << r_absorbing;
  // And less than the servo wall alone sends back (measured 0.28; a fixed
  // wall sends back 0.76 on this path: decision 0037).
  EXPECT_LT(r_absorbing, r_servo) << "servo wall " << r_servo << ", absorbing " << r_absorbing;
  // The servo still holds the top's stress once the echo has passed.
  EXPECT_LT(absorbing.top_stress_error, 0.02);
}

// A small specimen confined by four absorbing servo walls reaches its
// targets to the confinement stage's 2 %; a kick at its centre is then
// absorbed and the stresses come back to the same 2 %. Without local
// damping, only the dashpots take the kick's energy: a tenth of it left after
// 40 transits would be 5 % absorbed per transit, far less than a boundary
// matched to the medium takes. The same run at 1 and 2 threads gives the
// same bits.
TEST(AbsorbingWalls, AbsorbingServoWallsHoldTheConfinementAndTheirBits) {
  fe::Material m;
  fe::SpecimenSpec spec;
  spec.width = 0.03;
  spec.height = 0.03;
  spec.radius_min = 0.75e-3;
  spec.seed = 3;
  const fe::Specimen s = fe::make_specimen(m, spec);
  const double targets[4] = {4e6, 4e6, 2e6, 2e6};
  auto run = [&](int threads, double& absorbed, double& kinetic_after, double& worst_error) {
    fe::WorldSettings ws;
    ws.damping = 0.7;
    ws.threads = threads;
    ws.grain = 16;
    auto w = fe::make_world(s, ws);
    unbreakable(*w);
    w->set_absorbing_walls({1, 1, 1, 1});
    for (std::size_t k = 0; k < 4; ++k) {
      w->walls.mode[k] = fe::WallMode::servo;
      w->walls.target[k] = targets[k];
    }
    fe::run_to_equilibrium(*w, 1e-3, 0.02, 200000, 100);
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_NEAR(w->walls.stress(k, w->settings.thickness), targets[k], 0.02 * targets[k])
          << "wall " << k << " after the confinement";
    }
    w->reset_energy();
    // No local damping: only the dashpots take the kick's energy.
    w->settings.damping = 0.0;
    const double cx = 0.5 * (w->walls.pos[fe::kLeft] + w->walls.pos[fe::kRight]);
    const double cy = 0.5 * (w->walls.pos[fe::kBottom] + w->walls.pos[fe::kTop]);
    for (std::size_t i = 0; i < w->particles.size(); ++i) {
      if (std::hypot(w->particles.x[i] - cx, w->particles.y[i] - cy) < 3e-3) {
        w->particles.vx[i] = 0.2;
        w->particles.vy[i] = -0.1;
      }
    }
    double kinetic0 = 0.0;
    for (std::size_t i = 0; i < w->particles.size(); ++i) {
      kinetic0 += 0.5 * w->particles.mass[i] *
                  (w->particles.vx[i] * w->particles.vx[i] + w->particles.vy[i] * w->particles.vy[i]);
    }
    // About 40 transits of the box at the P-wave speed.
    const double c = fe::estimate_wave_speeds(*w).p;
    w->step();
    const std::uint64_t steps = static_cast<std::uint64_t>(40.0 * spec.width / c / w->dt);
    w->run(steps);
    EXPECT_TRUE(w->health.ok());
    w->evaluate_energy();
    absorbed = w->energy.absorbed / kinetic0;
    kinetic_after = w->energy.kinetic / kinetic0;
    worst_error = 0.0;
    for (std::size_t k = 0; k < 4; ++k) {
      double e = std::fabs(w->walls.stress(k, w->settings.thickness) - targets[k]) / targets[k];
      worst_error = std::max(worst_error, e);
    }
    return w->state_hash();
  };
  double absorbed1 = 0.0, kinetic1 = 0.0, error1 = 0.0;
  double absorbed2 = 0.0, kinetic2 = 0.0, error2 = 0.0;
  const std::uint64_t h1 = run(1, absorbed1, kinetic1, error1);
  const std::uint64_t h2 = run(2, absorbed2, kinetic2, error2);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(absorbed1, absorbed2);
  RecordProperty("absorbed_share", std::to_string(absorbed1));
  RecordProperty("kinetic_left", std::to_string(kinetic1));
  EXPECT_GT(absorbed1, 0.0);
  EXPECT_LT(kinetic1, 0.1) << "kinetic energy left of the kick";
  EXPECT_LT(error1, 0.02) << "largest wall stress error after the kick";
}

// One disk clamped between two fixed walls (pressed 1 um into each, so
// both contacts stay closed), kicked, no local damping; the bottom wall
// absorbs. At a step 1/67 of the critical one the bookkeeping's own residual
// (the strain read at the new positions, the kinetic at the mean of two
// velocities) is small: with reflective walls it stays within 1.2 % of the
// kick's energy over the same run. With the absorbing wall the dashpot takes
// the kick (absorbed above 90 % of it) and the balance still closes within
// 2 % of it; without its absorbed term the residual would be the whole kick.
TEST(AbsorbingWalls, DashpotWorkClosesTheEnergyBalance) {
  auto run = [](bool absorbing, double& absorbed, double& residual) {
    fe::WorldSettings ws;
    ws.damping = 0.0;
    ws.fixed_timestep = 1e-8;
    fe::World w(column_material(), ws);
    const double r = 1e-3, press = 1e-6;
    w.walls.pos = {-0.01, 0.01, 0.0, 2.0 * r - 2.0 * press};
    w.particles.add(0.0, r - press, r);
    w.update_masses();
    w.configure_walls();
    if (absorbing) w.set_absorbing_walls({0, 0, 1, 0});
    w.run(1);  // the near-wall list, at rest
    w.particles.vy[0] = -0.1;
    w.particles.vx[0] = 0.02;
    const double kick = 0.5 * w.particles.mass[0] * (0.1 * 0.1 + 0.02 * 0.02);
    w.run(1);  // the kinetic term holds the kick from here
    w.reset_energy();
    residual = 0.0;
    for (int block = 0; block < 20; ++block) {
      w.run(5000);
      w.evaluate_energy();
      residual = std::max(residual, std::fabs(w.energy.input() - w.energy.stored_and_lost()) / kick);
    }
    EXPECT_TRUE(w.health.ok());
    absorbed = w.energy.absorbed / kick;
  };
  double absorbed = 0.0, residual = 0.0, reflective_absorbed = 0.0, reflective_residual = 0.0;
  run(false, reflective_absorbed, reflective_residual);
  run(true, absorbed, residual);
  RecordProperty("reflective_residual", std::to_string(reflective_residual));
  RecordProperty("absorbing_residual", std::to_string(residual));
  RecordProperty("absorbed_share", std::to_string(absorbed));
  EXPECT_EQ(reflective_absorbed, 0.0);
  EXPECT_LT(reflective_residual, 0.012);
  EXPECT_GT(absorbed, 0.9);
  EXPECT_LT(residual, 0.02) << "absorbed " << absorbed << " of the kick";
}
