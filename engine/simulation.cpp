#include "engine/simulation.h"

#include "engine/band_sides.h"
#include "engine/fluid.h"
#include "engine/grading.h"
#include "engine/prefracture.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <charconv>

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

// Borehole pressure above which a run is absurd (health.h), Pa; 0: none.
double overpressure_bound(const Scene& scene) {
  const double confining = std::max(std::abs(scene.sigma_H), std::abs(scene.sigma_h));
  return kOverpressureFactor * (confining + std::max(0.0, scene.material.bond_tensile_mean));
}

std::string fixed1(double v) {
  char buf[512];  // any double in fixed notation fits
  const auto end = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 1).ptr;
  return std::string(buf, end);
}

std::string describe(const Health& h, const Scene& scene, std::uint64_t max_steps) {
  std::string s(to_string(h.status));
  s += " at step " + std::to_string(h.failed_step);
  if (h.status == RunStatus::timestep_above_critical) {
    s += " (dt is " + std::to_string(h.failed_value) + " x critical)";
  } else if (h.status == RunStatus::energy_drift) {
    s += " (relative balance error " + std::to_string(h.failed_value) + ")";
  } else if (h.status == RunStatus::overpressure) {
    s += " (borehole pressure " + fixed1(h.failed_value / 1e6) + " MPa > " +
         fixed1(overpressure_bound(scene) / 1e6) + " MPa = " +
         std::to_string(static_cast<int>(kOverpressureFactor)) +
         " x (largest confining stress + bond tensile mean))";
  } else if (h.status == RunStatus::specimen_disintegrated) {
    s += " (" + fixed1(100.0 * h.failed_value) + "% of the bonds broken; the bound is " +
         std::to_string(static_cast<int>(100.0 * kDisintegratedFraction)) + "%)";
  } else if (h.status == RunStatus::step_budget_exceeded) {
    s += " (budget " + std::to_string(max_steps) + " steps)";
  }
  return s;
}

TimeSample sample(World& w, double t0, double scale) {
  TimeSample s;
  s.time = (w.time - t0) * scale;
  for (const Crack& c : w.cracks) (c.type == CrackType::tensile ? s.cracks_tensile : s.cracks_shear) += 1;
  if (w.settings.track_energy) {
    w.evaluate_energy();
    s.kinetic = w.energy.kinetic;
    s.strain = w.energy.strain_contacts + w.energy.strain_bonds;
    // Both dissipate: local damping and the absorbing walls' dashpots.
    s.damping = w.energy.damping + w.energy.absorbed;
    s.friction = w.energy.friction;
    s.boundary_work = w.energy.boundary_work;
    s.fluid_work = w.energy.fluid_work;
    s.released = w.energy.released;
  }
  return s;
}

Snapshot make_snapshot(const World& w, const FluidNetwork& net, const Scene& scene, double cx,
                       double cy, double injected_time);

std::vector<std::uint8_t> particles_in_band(const World& w, const Scene& scene, double cx, double cy) {
  std::vector<std::uint8_t> in(w.particles.size(), 0);
  for (const PreFracture& pf : scene.prefractures) {
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (in_band(pf, cx, cy, w.particles.x[i], w.particles.y[i], w.particles.radius[i])) in[i] = 1;
    }
  }
  return in;
}

Snapshot make_snapshot(const World& w, const FluidNetwork& net, const Scene& scene, double cx,
                       double cy, double injected_time) {
  Snapshot s;
  const Particles& p = w.particles;
  s.time = injected_time;
  s.x = p.x;
  s.y = p.y;
  s.radius = p.radius;
  s.vx = p.vx;
  s.vy = p.vy;
  // Pressure next to a particle: the highest of the domains it bounds.
  s.pressure.assign(p.size(), 0.0);
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    for (std::uint32_t k = net.first[d]; k < net.first[d + 1]; ++k) {
      std::uint32_t v = net.vertex[k];
      s.pressure[v] = std::max(s.pressure[v], net.pressure[d]);
    }
  }
  s.in_band = particles_in_band(w, scene, cx, cy);
  s.cracks = w.cracks.size();
  return s;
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
    std::ptrdiff_t band = band_of(scene.prefractures, cx, cy, qx, qy);
    if (band >= 0) {
      const PreFracture& pf = scene.prefractures[static_cast<std::size_t>(band)];
      w.bonds.in_band[k] = 1;
      w.bonds.tensile_strength[k] *= pf.strength_ratio * pf.tensile_factor;
      w.bonds.shear_strength[k] *= pf.strength_ratio;
      ++marked;
    }
  }
  return marked;
}

void install_smooth_joints(World& w, const Scene& scene, double cx, double cy) {
  std::vector<Joint> joints;
  std::vector<std::uint8_t> cohesionless;
  for (const PreFracture& pf : scene.prefractures) {
    if (!pf.smooth_joint) continue;
    joints.push_back({cx + pf.distance, cy, std::cos(pf.theta), std::sin(pf.theta), pf.half_length});
    cohesionless.push_back(pf.joint_cohesionless ? 1 : 0);
  }
  if (joints.empty()) return;
  // A cohesionless joint's bonds are gone before any load: no crack, no energy.
  const Particles& p = w.particles;
  for (std::size_t k = 0; k < w.bonds.size(); ++k) {
    if (!w.bonds.intact[k]) continue;
    const std::uint32_t i = w.bonds.a[k], j = w.bonds.b[k];
    const std::int8_t code = joint_code(joints, p.x[i], p.y[i], p.x[j], p.y[j]);
    if (code < 0 || !cohesionless[static_cast<std::size_t>(code >> 1)]) continue;
    w.bonds.intact[k] = 0;
    w.bonds.fn[k] = w.bonds.fs[k] = w.bonds.m[k] = 0.0;
    w.bonds.load[k] = SlotLoad{};
  }
  w.set_joints(std::move(joints));
}

std::vector<PrefractureOutcome> classify_run(const Scene& scene, const SimulationResult& r,
                                             double borehole_x, double borehole_y) {
  std::vector<PrefractureOutcome> out;
  for (std::size_t k = 0; k < scene.prefractures.size(); ++k) {
    ClassifyInput in;
    in.cracks = r.cracks;
    in.borehole_x = borehole_x;
    in.borehole_y = borehole_y;
    in.borehole_radius = scene.borehole_radius;
    in.prefracture = scene.prefractures[k];
    in.sigma_H = scene.sigma_H;
    in.sigma_h = scene.sigma_h;
    in.particle_diameter = r.particle_diameter;
    in.injection_start = r.injection_start;
    if (k < r.band_trace.size()) in.trace = r.band_trace[k];
    out.push_back(classify(in, scene.analysis.classify));
  }
  return out;
}

SimulationResult simulate(const Scene& scene, const Specimen& specimen,
                          const SimulationControl& control) {
  auto wall0 = std::chrono::steady_clock::now();
  SimulationResult r;
  auto w = make_world(specimen, settings_for(scene));
  const double scale = std::max(1.0, scene.numerics.time_scale);
  const double cx = 0.5 * (specimen.walls[kLeft] + specimen.walls[kRight]);
  const double cy = 0.5 * (specimen.walls[kBottom] + specimen.walls[kTop]);
  if (scene.borehole_radius > 0.0) cut_borehole(*w, cx, cy, scene.borehole_radius);
  mark_prefracture_bonds(*w, scene, cx, cy);
  install_smooth_joints(*w, scene, cx, cy);

  // Confinement: servo walls to (sigma_H, sigma_h) until equilibrium.
  for (std::size_t k = 0; k < 4; ++k) {
    w->walls.mode[k] = WallMode::servo;
    w->walls.target[k] = k < 2 ? scene.sigma_H : scene.sigma_h;
  }
  bool stopped = false;
  const std::uint64_t budget = 400000;
  run_to_equilibrium(*w, 1e-3, 0.02, budget, control.poll_every, [&](std::uint64_t done) {
    if (control.should_stop && control.should_stop()) {
      stopped = true;
      return false;
    }
    if (control.progress) control.progress(static_cast<double>(done) / static_cast<double>(budget));
    return true;
  });
  r.confinement_time = w->time;
  w->reset_energy();

  // Injection: fluid network on the confined specimen, low damping.
  FluidNetwork net;
  if (scene.inject && w->health.ok() && !stopped) {
    // Time scaling (Numerics::time_scale): the same fluid problem s times faster.
    net.params.viscosity = scene.fluid.viscosity / scale;
    net.params.bulk_modulus = scene.fluid.bulk_modulus;
    net.params.aperture_force = scene.fluid.aperture_force;
    net.params.drained = scene.fluid.drained_boundary;
    net.params.cavitation = scene.fluid.cavitation;
    net.params.mode = scene.injection.mode;
    net.params.rate = scene.injection.rate * scale;
    net.params.pressure = scene.injection.pressure;
    net.params.borehole_x = cx;
    net.params.borehole_y = cy;
    net.params.bands = scene.prefractures;
    net.params.band_origin_x = cx;
    net.params.band_origin_y = cy;
    net.params.grading = specimen.spec.grading;
    net.interval = 1;
    build_fluid_network(*w, scene.fluid.permeability, net);
    w->fluid = &net;
    w->clear_topology_changed();
    w->compute_timestep();
    w->settings.damping = scene.numerics.damping_injection;
    w->reset_energy();
  }
  // After the confinement: its servo brings the walls to their stresses
  // undisturbed; the dashpots then take the injection's waves.
  if (scene.absorbing_walls) w->set_absorbing_walls({1, 1, 1, 1});
  const double t0 = w->time;
  r.injection_start = t0;
  SeismicTracker tracker(scene.analysis.seismic);
  const bool seismic = scene.outputs.seismicity && w->fluid != nullptr;
  if (seismic) tracker.begin(*w);
  auto borehole_pressure = [&] {
    return net.borehole >= 0 ? net.pressure[static_cast<std::size_t>(net.borehole)] : 0.0;
  };
  // The classification's length unit: the mean diameter (no disk changes
  // size or leaves during injection).
  // On a graded specimen, the fine region's mean: the bands lie in it.
  double sum_r = 0.0;
  std::size_t counted = 0;
  const Grading& grading = specimen.spec.grading;
  for (std::size_t i = 0; i < w->particles.size(); ++i) {
    if (grading.graded() && fine_distance(grading, w->particles.x[i], w->particles.y[i]) > 0.0) continue;
    sum_r += w->particles.radius[i];
    ++counted;
  }
  r.particle_diameter = counted ? 2.0 * sum_r / static_cast<double>(counted) : 0.0;
  // Injected time on every output clock (event durations stay mechanical).
  auto to_injected = [&](double t) { return t > t0 ? t0 + (t - t0) * scale : t; };
  // Each pre-fracture's band at every time-series sample (classify.h).
  r.band_trace.assign(w->fluid ? scene.prefractures.size() : 0, {});
  // The sides of each band, chosen at the injection's start: the trace's slip
  // and opening are their motion since (band_sides.h).
  std::vector<BandSides> sides;
  for (std::size_t k = 0; k < r.band_trace.size(); ++k) {
    sides.push_back(choose_band_sides(w->particles, scene.prefractures[k], cx, cy, r.particle_diameter,
                                      scene.analysis.classify));
  }
  std::vector<PressureSample> field;
  PorePolygons shapes;  // the pores' polygons, for the band's reading by area
  // Only the pre-fractures read them (their bands, a fault's leakage).
  const bool read_shapes = !scene.prefractures.empty();
  auto current_field = [&](std::vector<PressureSample>& out) {
    out.clear();
    out.reserve(net.domain_count());
    for (std::size_t d = 0; d < net.domain_count(); ++d) {
      out.push_back({net.cx[d], net.cy[d], net.pressure[d], net.volume[d], net.base[d] + net.mass[d]});
    }
  };
  auto current_shapes = [&] {
    if (!read_shapes) return;
    shapes.first.assign(net.first.begin(), net.first.end());
    shapes.x.resize(net.vertex.size());
    shapes.y.resize(net.vertex.size());
    for (std::size_t v = 0; v < net.vertex.size(); ++v) {
      shapes.x[v] = w->particles.x[net.vertex[v]];
      shapes.y[v] = w->particles.y[net.vertex[v]];
    }
  };
  const bool until_decided =
      scene.injection.until == InjectionUntil::decided && !scene.prefractures.empty();
  // injection.until = "decided": every pre-fracture's class has its
  // evidence and its observation window has passed (classify.h).
  auto all_settled = [&] {
    SimulationResult now;
    now.cracks = w->cracks;
    for (Crack& c : now.cracks) c.time = to_injected(c.time);
    now.particle_diameter = r.particle_diameter;
    now.injection_start = t0;
    now.band_trace = std::move(r.band_trace);  // borrowed, not copied, each sample
    const std::vector<PrefractureOutcome> outcomes = classify_run(scene, now, cx, cy);
    r.band_trace = std::move(now.band_trace);
    return std::all_of(outcomes.begin(), outcomes.end(),
                       [](const PrefractureOutcome& o) { return o.metrics.settled; });
  };
  bool decided = false;
  auto record = [&] {
    TimeSample ts = sample(*w, t0, scale);
    ts.injection_pressure = borehole_pressure();
    ts.injected_volume = net.injected;
    ts.events = static_cast<std::uint32_t>(tracker.event_count());
    r.timeseries.push_back(ts);
    if (!w->fluid) return;
    current_field(field);
    current_shapes();
    for (std::size_t k = 0; k < scene.prefractures.size(); ++k) {
      BandSample b = band_sample(field, scene.prefractures[k], cx, cy, r.particle_diameter,
                                 scene.analysis.classify, &shapes);
      b.time = ts.time;
      b.injected_volume = ts.injected_volume;
      b.borehole_pressure = ts.injection_pressure;
      band_motion(sides[k], w->particles, scene.prefractures[k], b.slip, b.opening);
      r.band_trace[k].push_back(std::move(b));
    }
    if (until_decided && !decided && all_settled()) {
      decided = true;
      r.decided_at = ts.time;
    }
  };
  record();
  if (w->fluid) {  // record() read the field as built
    r.initial_pressure = field;
    r.initial_shapes = shapes;
  }
  if (w->fluid) {
    const double duration = scene.injection.duration;  // injected (physical) time
    const double cadence = scene.outputs.timeseries_interval > 0.0 ? scene.outputs.timeseries_interval
                                                                    : duration / 100.0;
    double next_sample = cadence;
    std::size_t next_snapshot = 0;
    std::vector<double> snaps = scene.outputs.snapshot_times;
    std::sort(snaps.begin(), snaps.end());
    double running_max = 0.0;
    std::size_t cracks_at_max = 0;
    bool broke_down = false;
    auto injected_time = [&] { return (w->time - t0) * scale; };
    auto going = [&] { return injected_time() < duration && w->health.ok() && !decided; };
    const double p_bound = overpressure_bound(scene);
    const std::size_t bonds_made = w->bonds.size();
    while (going()) {
      for (std::uint64_t k = 0; k < control.poll_every && going(); ++k) {
        w->step();
        if (seismic) {
          // Not a World stage: the scene's tracker, timed into the same profile.
          StageTimer timer(w->profile, Stage::seismic_events);
          tracker.observe(*w);
        }
        double pb = borehole_pressure();
        r.max_pressure = std::max(r.max_pressure, pb);
        if (p_bound > 0.0 && pb > p_bound) w->health.fail(RunStatus::overpressure, w->steps, pb);
        if (!broke_down) {
          if (pb > running_max) {
            running_max = pb;
            cracks_at_max = w->cracks.size();
          }
          // Breakdown: the first fall of the borehole pressure by 10% from its
          // peak that comes with new cracks (early pressure noise is not one).
          if (running_max > 0.0 && pb < 0.9 * running_max && w->cracks.size() > cracks_at_max) {
            broke_down = true;
            r.breakdown_pressure = running_max;
          }
        }
        double now = injected_time();
        if (now >= next_sample) {
          record();
          next_sample += cadence;
        }
        while (next_snapshot < snaps.size() && now >= snaps[next_snapshot]) {
          r.snapshots.push_back(make_snapshot(*w, net, scene, cx, cy, now));
          ++next_snapshot;
        }
      }
      // Absurd runs (health.h), once a poll: the bonds left and the step budget.
      const double broken =
          bonds_made ? 1.0 - static_cast<double>(w->bonds.intact_count()) / static_cast<double>(bonds_made) : 0.0;
      if (broken > kDisintegratedFraction) w->health.fail(RunStatus::specimen_disintegrated, w->steps, broken);
      if (control.max_steps > 0 && w->steps > control.max_steps) {
        w->health.fail(RunStatus::step_budget_exceeded, w->steps, static_cast<double>(w->steps));
      }
      if (control.should_stop && control.should_stop()) {
        stopped = true;
        break;
      }
      if (control.progress) control.progress(std::min(1.0, injected_time() / duration));
    }
    if (!broke_down) r.breakdown_pressure = running_max;
    if (!decided) record();  // the end (a decided run ended on a sample)
    r.injected_volume = net.injected;
    r.mass_balance_error = net.mass_balance_error();
    r.fluid_rebuilds = net.rebuilds;
    r.fluid_implicit_steps = net.implicit_steps;
    r.fluid_explicit_steps = net.explicit_substeps;
    r.fluid_at_walls = net.at_walls;
    r.fluid_enclosed = net.enclosed;
    r.borehole_relocations = net.borehole_relocations;
    r.cavitation = net.params.cavitation;
    current_field(r.final_pressure);
    current_shapes();
    r.final_shapes = shapes;
    r.final_pressure_time = injected_time();
    w->fluid = nullptr;
  }

  if (stopped) w->health.fail(RunStatus::interrupted, w->steps, 0.0);
  r.status = w->health.status;
  if (r.status != RunStatus::ok) {
    r.reason = describe(w->health, scene, control.max_steps);
    r.failed_step = w->health.failed_step;
  }
  r.particles = w->particles.size();
  r.bonds = w->bonds.size();
  r.steps = w->steps;
  r.simulated_time = w->time;
  r.time_scale = scale;
  r.dt = w->dt;
  r.cracks = w->cracks;
  for (Crack& c : r.cracks) c.time = to_injected(c.time);
  r.energy_balance_error = w->settings.track_energy ? w->energy.relative_error() : 0.0;
  r.stage_seconds = w->profile.seconds;
  r.particle_in_band = particles_in_band(*w, scene, cx, cy);
  if (seismic) r.events = tracker.finish();
  for (SeismicEvent& e : r.events) {
    e.time = to_injected(e.time);
    e.peak_time = to_injected(e.peak_time);
  }
  r.outcomes = classify_run(scene, r, cx, cy);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

}  // namespace fracmap::engine
