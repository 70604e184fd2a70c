// Walls: their contact stiffness, the near-wall list, the wall forces
// stage and the walls' motion (servo or prescribed) at the end of a step.
#include "engine/walls.h"

#include <algorithm>
#include <cmath>

#include "engine/world.h"

namespace fracmap::engine {

void World::configure_walls() {
  walls.stiffness = material.contact_modulus * settings.thickness;
  walls.max_step = 0.02 * min_radius();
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

void World::wall_forces() {
  StageTimer timer(profile, Stage::wall_forces);
  walls.force = {0.0, 0.0, 0.0, 0.0};
  walls.contacts = {0, 0, 0, 0};
  const Particles& p = particles;
  const double kw = walls.stiffness;
  for (std::size_t e = 0; e < walls.near_particle.size(); ++e) {
    std::uint32_t i = walls.near_particle[e];
    walls.particle_fx[i] = 0.0;
    walls.particle_fy[i] = 0.0;
  }
  for (std::size_t e = 0; e < walls.near_particle.size(); ++e) {
    std::uint32_t i = walls.near_particle[e];
    std::size_t w = walls.near_wall[e];
    double r = p.radius[i];
    double dist = 0.0;
    switch (w) {
      case kLeft: dist = p.x[i] - walls.pos[kLeft]; break;
      case kRight: dist = walls.pos[kRight] - p.x[i]; break;
      case kBottom: dist = p.y[i] - walls.pos[kBottom]; break;
      default: dist = walls.pos[kTop] - p.y[i]; break;
    }
    double overlap = r - dist;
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
  }
}

// Servo or prescribed motion of each wall over the step, then its boundary
// work; a wall that moved half a skin since the rebuild renews the lists.
void World::move_walls() {
  const double h = dt;
  const bool track = settings.track_energy;
  const double t = settings.thickness;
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
