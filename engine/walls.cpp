// Walls: their contact stiffness, the near-wall list, the wall forces
// stage and the walls' motion (servo or prescribed) at the end of a step.
#include "engine/walls.h"

#include <algorithm>
#include <cmath>

#include "engine/seismic.h"
#include "engine/world.h"

namespace fracmap::engine {

void World::configure_walls() {
  walls.stiffness = material.contact_modulus * settings.thickness;
  walls.max_step = 0.02 * min_radius();
}

void World::set_absorbing_walls(const std::array<std::uint8_t, 4>& which) {
  walls.absorbing = which;
  const WaveSpeeds c = estimate_wave_speeds(*this);
  walls.impedance_p = c.density * c.p;
  walls.impedance_s = c.density * c.s;
}

// The (particle, wall) pairs within the skin, sorted by particle, and the
// positions the walls' motion is measured from until the next rebuild.
void World::find_near_walls() {
  const std::size_t n = particles.size();
  walls.near_particle.clear();
  walls.near_wall.clear();
  walls.particle_fx.assign(n, 0.0);
  walls.particle_fy.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double reach = particles.radius[i] + skin_;
    double px = particles.x[i], py = particles.y[i];
    const double dist[4] = {px - walls.pos[kLeft], walls.pos[kRight] - px,
                            py - walls.pos[kBottom], walls.pos[kTop] - py};
    for (std::size_t w = 0; w < 4; ++w) {
      if (walls.active[w] && dist[w] < reach) {
        walls.near_particle.push_back(static_cast<std::uint32_t>(i));
        walls.near_wall.push_back(static_cast<std::uint8_t>(w));
      }
    }
  }
  walls.pos_ref = walls.pos;
}

namespace {

// Gap between particle i's centre and wall w (< radius: touching).
double wall_distance(const Particles& p, const Walls& walls, std::uint32_t i, std::size_t w) {
  switch (w) {
    case kLeft: return p.x[i] - walls.pos[kLeft];
    case kRight: return walls.pos[kRight] - p.x[i];
    case kBottom: return p.y[i] - walls.pos[kBottom];
    default: return walls.pos[kTop] - p.y[i];
  }
}

}  // namespace

void World::wall_forces() {
  StageTimer timer(profile, Stage::wall_forces);
  walls.force = {0.0, 0.0, 0.0, 0.0};
  walls.contacts = {0, 0, 0, 0};
  const Particles& p = particles;
  const double kw = walls.stiffness;
  const std::size_t entries = walls.near_particle.size();
  for (std::size_t e = 0; e < entries; ++e) {
    std::uint32_t i = walls.near_particle[e];
    walls.particle_fx[i] = 0.0;
    walls.particle_fy[i] = 0.0;
  }
  // Absorbing walls: each wall's length is shared among the particles
  // touching it by radius, so the dashpots of a wall sum to impedance x
  // length x t for a uniform motion, the continuum's boundary; a share is
  // at most the particle's diameter.
  const bool absorb = walls.any_absorbing();
  std::array<double, 4> touching_radii{0.0, 0.0, 0.0, 0.0};
  if (absorb) {
    walls.dashpot_fx.assign(entries, 0.0);
    walls.dashpot_fy.assign(entries, 0.0);
    walls.dashpot_vx.assign(entries, 0.0);
    walls.dashpot_vy.assign(entries, 0.0);
    for (std::size_t e = 0; e < entries; ++e) {
      std::uint32_t i = walls.near_particle[e];
      std::size_t w = walls.near_wall[e];
      if (walls.absorbing[w] && p.radius[i] > wall_distance(p, walls, i, w)) {
        touching_radii[w] += p.radius[i];
      }
    }
  }
  const double t = settings.thickness;
  for (std::size_t e = 0; e < entries; ++e) {
    std::uint32_t i = walls.near_particle[e];
    std::size_t w = walls.near_wall[e];
    double r = p.radius[i];
    double overlap = r - wall_distance(p, walls, i, w);
    if (overlap <= 0.0) continue;
    double f = kw * overlap;
    walls.force[w] += f;
    walls.contacts[w] += 1;
    switch (w) {
      case kLeft: walls.particle_fx[i] += f; break;
      case kRight: walls.particle_fx[i] -= f; break;
      case kBottom: walls.particle_fy[i] += f; break;
      default: walls.particle_fy[i] -= f; break;
    }
    if (absorb && walls.absorbing[w] && !p.fixed[i]) {
      // At most its own diameter: a particle alone on a wall does not carry
      // the whole wall's dashpot (nor become unstable with it).
      const double area = std::min(walls.length(w) * r / touching_radii[w], 2.0 * r) * t;  // m^2
      const bool normal_x = w < 2;
      const double vx = p.vx[i], vy = p.vy[i];
      const double fx = -(normal_x ? walls.impedance_p : walls.impedance_s) * area * vx;
      const double fy = -(normal_x ? walls.impedance_s : walls.impedance_p) * area * vy;
      walls.particle_fx[i] += fx;
      walls.particle_fy[i] += fy;
      walls.dashpot_fx[e] = fx;
      walls.dashpot_fy[e] = fy;
      walls.dashpot_vx[e] = vx;
      walls.dashpot_vy[e] = vy;
    }
  }
}

// Servo or prescribed motion of each wall over the step, then its boundary
// work; a wall that moved half a skin since the rebuild renews the lists.
void World::move_walls() {
  const double h = dt;
  const bool track = settings.track_energy;
  const double t = settings.thickness;
  // The dashpots' work over the step, as the damping's (integrate.cpp):
  // the force at v(t - dt/2) against the mean of the step's two velocities.
  if (track && walls.any_absorbing()) {
    const Particles& p = particles;
    double absorbed = 0.0;
    for (std::size_t e = 0; e < walls.dashpot_fx.size(); ++e) {
      std::uint32_t i = walls.near_particle[e];
      absorbed -= (walls.dashpot_fx[e] * (walls.dashpot_vx[e] + p.vx[i]) +
                   walls.dashpot_fy[e] * (walls.dashpot_vy[e] + p.vy[i])) *
                  0.5 * h;
    }
    energy.absorbed += absorbed;
  }
  for (std::size_t w = 0; w < 4; ++w) {
    std::size_t ws = w;
    if (!walls.active[ws]) continue;
    if (walls.mode[ws] == WallMode::servo) {
      double len = walls.length(w);
      double error = walls.stress(w, t) - walls.target[ws];  // > 0: too much stress
      double k_total = std::max(1, walls.contacts[ws]) * walls.stiffness;
      double step_in = -walls.servo_gain * error * len * t / k_total;
      step_in = std::clamp(step_in, -walls.max_step, walls.max_step);
      walls.set_inward_velocity(w, step_in / h);
    } else if (walls.mode[ws] == WallMode::fixed) {
      walls.vel[ws] = 0.0;
    }
    if (track) energy.boundary_work += walls.force[ws] * walls.inward_velocity(w) * h;
    walls.pos[ws] += walls.vel[ws] * h;
    if (std::fabs(walls.pos[ws] - walls.pos_ref[ws]) > 0.5 * skin_) needs_rebuild_ = true;
  }
}

}  // namespace fracmap::engine
