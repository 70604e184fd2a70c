#include "engine/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace fracmap::engine {

namespace {

WorldSettings settings_for(const Scene& scene) {
  WorldSettings s;
  s.thickness = scene.thickness;
  s.damping = scene.numerics.damping_preparation;
  s.timestep_safety = scene.numerics.timestep_safety;
  s.fixed_timestep = scene.numerics.fixed_timestep;
  s.mass_scaling = scene.numerics.mass_scaling;
  s.threads = scene.numerics.threads;
  s.track_energy = scene.outputs.energy;
  return s;
}

std::string describe(const Health& h) {
  std::string s(to_string(h.status));
  s += " at step " + std::to_string(h.failed_step);
  if (h.status == RunStatus::timestep_above_critical) {
    s += " (dt is " + std::to_string(h.failed_value) + " x critical)";
  } else if (h.status == RunStatus::energy_drift) {
    s += " (relative balance error " + std::to_string(h.failed_value) + ")";
  }
  return s;
}

TimeSample sample(World& w, double t0) {
  TimeSample s;
  s.time = w.time - t0;
  for (const Crack& c : w.cracks) (c.type == CrackType::tensile ? s.cracks_tensile : s.cracks_shear) += 1;
  if (w.settings.track_energy) {
    w.evaluate_energy();
    s.kinetic = w.energy.kinetic;
    s.strain = w.energy.strain_contacts + w.energy.strain_bonds;
    s.damping = w.energy.damping;
    s.friction = w.energy.friction;
    s.boundary_work = w.energy.boundary_work;
    s.fluid_work = w.energy.fluid_work;
    s.released = w.energy.released;
  }
  return s;
}

std::vector<std::uint8_t> particles_in_band(const World& w, const Scene& scene, double cx, double cy) {
  std::vector<std::uint8_t> in(w.particles.size(), 0);
  for (const PreFracture& pf : scene.prefractures) {
    double ux = std::cos(pf.theta), uy = std::sin(pf.theta);
    double px = cx + pf.distance, py = cy;
    for (std::size_t i = 0; i < in.size(); ++i) {
      double dx = w.particles.x[i] - px, dy = w.particles.y[i] - py;
      double along = dx * ux + dy * uy, across = -dx * uy + dy * ux;
      double r = w.particles.radius[i];
      if (std::fabs(along) <= pf.half_length && std::fabs(across) <= 0.5 * pf.thickness + r) in[i] = 1;
    }
  }
  return in;
}

}  // namespace

std::size_t mark_prefracture_bonds(World& w, const Scene& scene, double cx, double cy) {
  std::size_t marked = 0;
  const Particles& p = w.particles;
  for (std::size_t k = 0; k < w.bonds.size(); ++k) {
    std::uint32_t i = w.bonds.a[k], j = w.bonds.b[k];
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    double d = std::sqrt(dx * dx + dy * dy);
    double frac = d > 0.0 ? (p.radius[i] + 0.5 * (d - p.radius[i] - p.radius[j])) / d : 0.5;
    double qx = p.x[i] + frac * dx, qy = p.y[i] + frac * dy;  // contact point
    for (const PreFracture& pf : scene.prefractures) {
      double ux = std::cos(pf.theta), uy = std::sin(pf.theta);
      double rx = qx - (cx + pf.distance), ry = qy - cy;
      double along = rx * ux + ry * uy, across = -rx * uy + ry * ux;
      if (std::fabs(along) <= pf.half_length && std::fabs(across) <= 0.5 * pf.thickness) {
        w.bonds.in_band[k] = 1;
        w.bonds.tensile_strength[k] *= pf.strength_ratio;
        w.bonds.shear_strength[k] *= pf.strength_ratio;
        ++marked;
        break;
      }
    }
  }
  return marked;
}

SimulationResult simulate(const Scene& scene, const Specimen& specimen,
                          const SimulationControl& control) {
  auto wall0 = std::chrono::steady_clock::now();
  SimulationResult r;
  auto w = make_world(specimen, settings_for(scene));
  const double cx = 0.5 * (specimen.walls[kLeft] + specimen.walls[kRight]);
  const double cy = 0.5 * (specimen.walls[kBottom] + specimen.walls[kTop]);
  if (scene.borehole_radius > 0.0) cut_borehole(*w, cx, cy, scene.borehole_radius);
  mark_prefracture_bonds(*w, scene, cx, cy);

  // Confinement: servo walls to (sigma_H, sigma_h) until equilibrium.
  for (std::size_t k = 0; k < 4; ++k) {
    w->walls.mode[k] = WallMode::servo;
    w->walls.target[k] = k < 2 ? scene.sigma_H : scene.sigma_h;
  }
  bool stopped = false;
  const std::uint64_t budget = 400000;
  std::uint64_t done = 0;
  while (done < budget && w->health.ok()) {
    done += w->run(std::min<std::uint64_t>(control.poll_every, budget - done));
    if (control.should_stop && control.should_stop()) {
      stopped = true;
      break;
    }
    if (control.progress) control.progress(static_cast<double>(done) / static_cast<double>(budget));
    bool walls_ok = true;
    for (std::size_t k = 0; k < 4; ++k) {
      double err = std::fabs(w->walls.stress(k, w->settings.thickness) - w->walls.target[k]);
      if (err > 0.02 * std::max(w->walls.target[k], 1.0)) walls_ok = false;
    }
    if (walls_ok && w->unbalanced_force_ratio() < 1e-3) break;
  }
  r.confinement_time = w->time;
  w->reset_energy();
  r.timeseries.push_back(sample(*w, w->time));

  if (stopped) w->health.fail(RunStatus::interrupted, w->steps, 0.0);
  r.status = w->health.status;
  if (r.status != RunStatus::ok) {
    r.reason = describe(w->health);
    r.failed_step = w->health.failed_step;
  }
  r.particles = w->particles.size();
  r.bonds = w->bonds.size();
  r.steps = w->steps;
  r.simulated_time = w->time;
  r.dt = w->dt;
  r.cracks = w->cracks;
  r.energy_balance_error = w->settings.track_energy ? w->energy.relative_error() : 0.0;
  r.stage_seconds = w->profile.seconds;
  r.particle_in_band = particles_in_band(*w, scene, cx, cy);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace fracmap::engine
