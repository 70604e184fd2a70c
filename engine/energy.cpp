// The energy's state terms (strain of contacts, walls and bonds; kinetic)
// and its balance check (energy.h has the path terms and the balance).
#include "engine/energy.h"

#include <algorithm>

#include "engine/parallel.h"
#include "engine/world.h"

namespace fracmap::engine {

void World::evaluate_energy() {
  const Contacts& c = contacts;
  const double t = settings.thickness;
  const Particles& p = particles;
  const double kap = material.stiffness_ratio;
  energy.strain_contacts = deterministic_sum(c.size(), settings.threads, [&](std::size_t k) {
    if (!c.touching[k]) return 0.0;
    double kn = c.kn[k];
    return 0.5 * c.fn[k] * c.fn[k] / kn + 0.5 * c.fs[k] * c.fs[k] / (kn / kap);
  });
  // Walls are rigid with contact springs: their strain counts as contact strain.
  double wall_strain = 0.0;
  for (std::size_t e = 0; e < walls.near_particle.size(); ++e) {
    std::uint32_t i = walls.near_particle[e];
    std::size_t w = walls.near_wall[e];
    double dist = w == kLeft     ? p.x[i] - walls.pos[kLeft]
                  : w == kRight  ? walls.pos[kRight] - p.x[i]
                  : w == kBottom ? p.y[i] - walls.pos[kBottom]
                                 : walls.pos[kTop] - p.y[i];
    double overlap = p.radius[i] - dist;
    if (overlap > 0.0) wall_strain += 0.5 * walls.stiffness * overlap * overlap;
  }
  energy.strain_contacts += wall_strain;
  const Bonds& bd = bonds;
  energy.strain_bonds = deterministic_sum(bd.size(), settings.threads, [&](std::size_t k) {
    if (!bd.intact[k]) return 0.0;
    double r = bd.radius[k];
    double area = 2.0 * r * t;
    double inert = (2.0 / 3.0) * t * r * r * r;
    return 0.5 * bd.fn[k] * bd.fn[k] / (bd.kn[k] * area) +
           0.5 * bd.fs[k] * bd.fs[k] / (bd.ks[k] * area) +
           0.5 * bd.m[k] * bd.m[k] / (bd.kn[k] * inert);
  });
  energy.kinetic = kinetic_now_;
  if (steps == 0) {
    energy.kinetic = deterministic_sum(p.size(), settings.threads, [&](std::size_t i) {
      return 0.5 * (p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
                    p.inertia[i] * p.omega[i] * p.omega[i]);
    });
  }
}

double World::check_energy_balance(double warn, double fail) {
  evaluate_energy();
  double e = energy.relative_error();
  health.max_energy_error = std::max(health.max_energy_error, e);
  if (e > warn) health.energy_warnings += 1;
  if (e > fail) health.fail(RunStatus::energy_drift, steps, e);
  return e;
}

void World::reset_energy() {
  evaluate_energy();
  Energy e;
  e.strain_contacts = energy.strain_contacts;
  e.strain_bonds = energy.strain_bonds;
  e.kinetic = energy.kinetic;
  e.initial = e.strain_contacts + e.strain_bonds + e.kinetic;
  energy = e;
}

}  // namespace fracmap::engine
