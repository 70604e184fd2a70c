#include "engine/labtest.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/vec.h"

namespace fracmap::engine {

namespace {

WorldSettings lab_settings(const LabOptions& o) {
  WorldSettings s;
  s.damping = o.damping;
  s.threads = o.threads;
  s.track_energy = false;
  return s;
}

// Platen strain rate (1/s) for a specimen of length `length`.
double strain_rate(const World& w, const LabOptions& o, double length) {
  double c = std::sqrt(w.material.contact_modulus / w.material.density);
  return o.loading_rate * c / length;
}

void make_unbreakable(World& w) {
  for (std::size_t k = 0; k < w.bonds.size(); ++k) {
    w.bonds.tensile_strength[k] = std::numeric_limits<double>::infinity();
    w.bonds.shear_strength[k] = std::numeric_limits<double>::infinity();
  }
}

// Removes (without recording a crack) the bonds whose line of centres
// crosses the segment y = yc, |x - xc| < a.
void cut_notch(World& w, double xc, double yc, double a) {
  const Particles& p = w.particles;
  Bonds& bd = w.bonds;
  for (std::size_t k = 0; k < bd.size(); ++k) {
    std::uint32_t i = bd.a[k], j = bd.b[k];
    double da = p.y[i] - yc, db = p.y[j] - yc;
    if ((da > 0.0) == (db > 0.0) || da == db) continue;
    double x = p.x[i] + (p.x[j] - p.x[i]) * da / (da - db);
    if (std::fabs(x - xc) >= a) continue;
    bd.intact[k] = 0;
    bd.fn[k] = bd.fs[k] = bd.m[k] = 0.0;
  }
}

void count_cracks(const World& w, std::size_t& tensile, std::size_t& shear) {
  tensile = shear = 0;
  for (const Crack& c : w.cracks) (c.type == CrackType::tensile ? tensile : shear) += 1;
}

}  // namespace

namespace {

// Diffusivity k K_f / (mu phi) over the domains other than `slot`: k the
// affine permeability (network_permeability's sum, x and y averaged), phi the
// porosity.
double rock_diffusivity(const World& w, const FluidNetwork& net, std::size_t slot) {
  double pore = 0.0, area = 0.0;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    if (d == slot) continue;
    pore += net.volume[d];
    area += net.area[d];
  }
  double sum = 0.0;
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (net.pipe_b[k] < 0 || net.pipe_open[k]) continue;
    const auto a = static_cast<std::size_t>(net.pipe_a[k]), b = static_cast<std::size_t>(net.pipe_b[k]);
    if (a == slot || b == slot) continue;
    const double dx = net.cx[b] - net.cx[a], dy = net.cy[b] - net.cy[a];
    const double wk = net.pipe_aperture[k];
    sum += 0.5 * wk * wk * wk * (dx * dx + dy * dy) / net.pipe_length[k];
  }
  if (area <= 0.0 || pore <= 0.0) return 0.0;
  const double k = sum / (12.0 * area);
  const double phi = pore / (w.settings.thickness * area);
  return k * net.params.bulk_modulus / (net.params.viscosity * phi);
}

}  // namespace

LeakOffResult leak_off_test(const Specimen& specimen, const LeakOffOptions& o) {
  LeakOffResult out;
  WorldSettings ws;
  auto w = make_world(specimen, ws);
  const double cx = 0.5 * (specimen.walls[kLeft] + specimen.walls[kRight]);
  const double cy = 0.5 * (specimen.walls[kBottom] + specimen.walls[kTop]);
  cut_borehole(*w, cx, cy, o.borehole_radius);
  const double rmin = w->min_radius();
  std::vector<std::uint8_t> keep(w->particles.size(), 1);
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (std::fabs(w->particles.x[i] - cx) < o.half_length && std::fabs(w->particles.y[i] - cy) < o.cut * rmin) {
      keep[i] = 0;
    }
  }
  w->remove_particles(keep);
  for (auto& f : w->particles.fixed) f = 1;  // a rigid skeleton: fluid only
  w->step();
  w->clear_topology_changed();
  FluidNetwork net;
  net.params.viscosity = 1e-3;
  net.params.bulk_modulus = 2e9;
  net.params.aperture_force = 1e300;  // every pipe at w0
  net.params.borehole_x = cx;
  net.params.borehole_y = cy;
  build_fluid_network(*w, 1e-15, net);
  if (net.borehole < 0) return out;
  const auto slot = static_cast<std::size_t>(net.borehole);
  const std::uint32_t b0 = net.first[slot], n = net.first[slot + 1] - b0;
  for (std::uint32_t k = 0; k < n; ++k) {
    std::uint32_t i = net.vertex[b0 + k], j = net.vertex[b0 + next_around(k, n)];
    out.perimeter += length(w->particles.x[j] - w->particles.x[i], w->particles.y[j] - w->particles.y[i]);
  }
  out.diffusivity = rock_diffusivity(*w, net, slot);
  if (!(out.diffusivity > 0.0)) return out;
  const double t_lo = o.length_lo * o.length_lo / out.diffusivity;
  const double t_hi = o.length_hi * o.length_hi / out.diffusivity;
  net.held.assign(net.domain_count(), std::numeric_limits<double>::quiet_NaN());
  net.held[slot] = o.pressure;
  const double dt = t_hi / o.steps;
  std::vector<double> ts, vs;
  bool converged = true;
  for (int s = 1; s <= o.steps; ++s) {
    converged = fluid_step(*w, net, dt) && converged;
    const double t = s * dt;
    if (t >= t_lo) {
      ts.push_back(std::log(t));
      vs.push_back(std::log(net.injected - net.mass[slot]));
    }
  }
  out.slope = fit_slope(ts, vs);
  out.coefficient = (net.injected - net.mass[slot]) / (out.perimeter * std::sqrt(t_hi));
  const auto part = static_cast<std::ptrdiff_t>(ts.size() / 4);
  for (std::ptrdiff_t q = 0; q < 4 && part > 1; ++q) {
    std::vector<double> tq(ts.begin() + q * part, ts.begin() + (q + 1) * part);
    std::vector<double> vq(vs.begin() + q * part, vs.begin() + (q + 1) * part);
    out.part_slope[q] = fit_slope(tq, vq);
    out.part_length[q] = std::sqrt(out.diffusivity * std::exp(tq.front()));
  }
  out.ok = converged;
  return out;
}

double fit_slope(const std::vector<double>& x, const std::vector<double>& y) {
  std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return 0.0;
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

UniaxialResult uniaxial_test(const Specimen& specimen, const LabOptions& o) {
  UniaxialResult r;
  auto w = make_world(specimen, lab_settings(o));
  if (o.elastic_strain > 0.0) make_unbreakable(*w);
  const double t = w->settings.thickness;
  const double seat_stress =
      0.02 * std::max(specimen.spec.consolidation_strain * specimen.material.contact_modulus, 1e5);
  // Release the lateral walls; seat the platens at a small stress.
  w->walls.active[kLeft] = w->walls.active[kRight] = 0;
  for (std::size_t k : {std::size_t{kBottom}, std::size_t{kTop}}) {
    w->walls.mode[k] = WallMode::servo;
    w->walls.target[k] = seat_stress;
  }
  w->invalidate();
  r.steps += run_to_equilibrium(*w, 1e-3, 0.05, 100000, 100);

  // Lateral extent from the particles on either side.
  const Particles& p = w->particles;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (std::size_t i = 0; i < p.size(); ++i) {
    xmin = std::min(xmin, p.x[i] - p.radius[i]);
    xmax = std::max(xmax, p.x[i] + p.radius[i]);
  }
  const double band = 2.0 * w->max_radius();
  std::vector<std::uint32_t> left, right;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i] - p.radius[i] < xmin + band) left.push_back(static_cast<std::uint32_t>(i));
    if (p.x[i] + p.radius[i] > xmax - band) right.push_back(static_cast<std::uint32_t>(i));
  }
  auto width_now = [&] {
    double l = 0.0, rr = 0.0;
    for (std::uint32_t i : left) l += p.x[i];
    for (std::uint32_t i : right) rr += p.x[i];
    return rr / static_cast<double>(right.size()) - l / static_cast<double>(left.size());
  };
  const double w0 = width_now();
  const double span0 = xmax - xmin;
  const double h0 = w->walls.pos[kTop] - w->walls.pos[kBottom];
  const double stress0 = 0.5 * (w->walls.force[kTop] + w->walls.force[kBottom]) / (span0 * t);

  // Load: both platens move inward at half the strain rate each.
  const double v = 0.5 * strain_rate(*w, o, h0) * h0;
  for (std::size_t k : {std::size_t{kBottom}, std::size_t{kTop}}) {
    w->walls.mode[k] = WallMode::velocity;
    w->walls.set_inward_velocity(k, v);
  }
  double peak = 0.0;
  while (w->health.ok()) {
    r.steps += w->run(o.record_every);
    double h = w->walls.pos[kTop] - w->walls.pos[kBottom];
    double ea = (h0 - h) / h0;
    double el = (width_now() - w0) / w0;
    double span = span0 * (1.0 + el);
    double sa = 0.5 * (w->walls.force[kTop] + w->walls.force[kBottom]) / (span * t) - stress0;
    r.curve.push_back({ea, el, sa});
    if (sa > peak) {
      peak = sa;
      r.peak_strain = ea;
    }
    if (o.elastic_strain > 0.0 && ea >= o.elastic_strain) break;
    if (ea >= o.max_strain) break;
    if (peak > 0.0 && sa < o.post_peak_drop * peak && ea > r.peak_strain) break;
  }
  r.status = w->health.status;
  r.ucs = o.elastic_strain > 0.0 ? 0.0 : peak;
  // Fit window: 10%-50% of peak (elastic test: 20%-100% of the final stress).
  double lo = o.elastic_strain > 0.0 ? 0.2 * peak : 0.1 * peak;
  double hi = o.elastic_strain > 0.0 ? peak : 0.5 * peak;
  std::vector<double> ea, el, sa;
  for (const CurvePoint& c : r.curve) {
    if (c.axial_strain > r.peak_strain) break;
    if (c.axial_stress < lo || c.axial_stress > hi) continue;
    ea.push_back(c.axial_strain);
    el.push_back(c.lateral_strain);
    sa.push_back(c.axial_stress);
  }
  r.youngs_modulus = fit_slope(ea, sa);
  r.poisson_ratio = fit_slope(ea, el);
  r.particles = w->particles.size();
  count_cracks(*w, r.cracks_tensile, r.cracks_shear);
  return r;
}

TensileResult direct_tension_test(const Specimen& specimen, const LabOptions& o) {
  TensileResult r;
  auto w = make_world(specimen, lab_settings(o));
  const double t = w->settings.thickness;
  Particles& p = w->particles;
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  double xmin = ymin, xmax = -ymin;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ymin = std::min(ymin, p.y[i] - p.radius[i]);
    ymax = std::max(ymax, p.y[i] + p.radius[i]);
    xmin = std::min(xmin, p.x[i] - p.radius[i]);
    xmax = std::max(xmax, p.x[i] + p.radius[i]);
  }
  const double band = 2.0 * w->max_radius();
  std::vector<std::uint32_t> top, bottom;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] + p.radius[i] > ymax - band) top.push_back(static_cast<std::uint32_t>(i));
    else if (p.y[i] - p.radius[i] < ymin + band) bottom.push_back(static_cast<std::uint32_t>(i));
  }
  for (std::uint32_t i : top) p.fixed[i] = 1;
  for (std::uint32_t i : bottom) p.fixed[i] = 1;
  if (o.notch_half_length > 0.0) {
    cut_notch(*w, 0.5 * (xmin + xmax), 0.5 * (ymin + ymax), o.notch_half_length);
  }
  w->walls.active = {0, 0, 0, 0};
  if (o.lateral_stress > 0.0) {
    for (std::size_t k : {std::size_t{kLeft}, std::size_t{kRight}}) {
      w->walls.active[k] = 1;
      w->walls.mode[k] = WallMode::servo;
      w->walls.target[k] = o.lateral_stress;
    }
  }
  w->invalidate();
  // Let the locked-in consolidation stress relax with the grips held (and
  // the lateral walls reach their stress).
  r.steps += run_to_equilibrium(*w, 1e-3, o.lateral_stress > 0.0 ? 0.02 : 1.0, 100000, 100);
  auto grip_force = [&] {
    double ft = 0.0, fb = 0.0;
    for (std::uint32_t i : top) ft -= p.fy[i];
    for (std::uint32_t i : bottom) fb += p.fy[i];
    return 0.5 * (ft + fb);  // > 0: tension carried by the specimen
  };
  const double f0 = grip_force();
  const double gauge = ymax - ymin;
  const double v = 0.5 * strain_rate(*w, o, gauge) * gauge;
  for (std::uint32_t i : top) p.vy[i] = v;
  for (std::uint32_t i : bottom) p.vy[i] = -v;
  double peak = 0.0;
  double strain = 0.0;
  while (w->health.ok()) {
    r.steps += w->run(o.record_every);
    strain += 2.0 * v * w->dt * static_cast<double>(o.record_every) / gauge;
    double f = grip_force() - f0;
    if (f > peak) {
      peak = f;
      r.peak_strain = strain;
    }
    if (peak > 0.0 && f < o.post_peak_drop * peak && strain > r.peak_strain) break;
    if (strain > o.max_strain) break;
  }
  r.status = w->health.status;
  r.width = xmax - xmin;
  r.peak_force = peak;
  r.tensile_strength = peak / (r.width * t);
  if (o.notch_half_length > 0.0) {
    const double a = o.notch_half_length;
    r.notch_half_length = a;
    const double pi = std::numbers::pi;
    r.fracture_toughness = r.tensile_strength * std::sqrt(pi * a / std::cos(pi * a / r.width));
  }
  r.particles = p.size();
  count_cracks(*w, r.cracks_tensile, r.cracks_shear);
  return r;
}

namespace {

// (1/(12 A)) sum L w0^3 over the pipes between two domains: the formula at
// zero force, the "specified" permeability of the reference.
double specified_permeability(const FluidNetwork& net) {
  double s = 0.0;
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (net.pipe_b[k] < 0) continue;
    double w0 = net.pipe_w0[k];
    s += net.pipe_length[k] * w0 * w0 * w0;
  }
  double area = net.network_area();
  return area > 0.0 ? s / (12.0 * area) : 0.0;
}

PermeabilityState measure(World& w, FluidNetwork& net) {
  PermeabilityState s;
  s.darcy_x = darcy_permeability(w, net, true);
  s.darcy_y = darcy_permeability(w, net, false);
  // Apertures and conductances are those of the last fluid step, on the
  // same (unmoved) particles.
  s.network_x = net.network_permeability(w, true);
  s.network_y = net.network_permeability(w, false);
  s.formula = net.formula_permeability();
  s.specified = specified_permeability(net);
  s.residual_aperture = net.params.residual_aperture;
  s.aperture_force = net.params.aperture_force;
  const double t = w.settings.thickness;
  s.stress_x = 0.5 * (w.walls.stress(kLeft, t) + w.walls.stress(kRight, t));
  s.stress_y = 0.5 * (w.walls.stress(kBottom, t) + w.walls.stress(kTop, t));
  for (std::int64_t b : net.pipe_b) s.pipes += b >= 0 ? 1 : 0;
  s.domains = net.domain_count();
  return s;
}

}  // namespace

double darcy_permeability(World& w, FluidNetwork& net, bool along_x) {
  if (w.topology_changed()) {  // the network must be the world's
    rebuild_fluid_network(w, net);
    w.clear_topology_changed();
  }
  const Particles& p = w.particles;
  const std::size_t n = net.domain_count();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::uint32_t v : net.vertex) {
    double u = along_x ? p.x[v] : p.y[v];
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  if (n == 0 || !(hi > lo)) return 0.0;
  const double band = 3.0 * w.max_radius();
  const double p_in = 1e5;
  net.held.assign(n, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t d = 0; d < n; ++d) {
    double u = along_x ? net.cx[d] : net.cy[d];
    if (u < lo + band) net.held[d] = p_in;
    else if (u > hi - band) net.held[d] = 0.0;
  }
  auto done = [&](double k) {
    net.held.clear();
    std::fill(w.particles.ext_fx.begin(), w.particles.ext_fx.end(), 0.0);
    std::fill(w.particles.ext_fy.begin(), w.particles.ext_fy.end(), 0.0);
    return k;
  };
  // A step of no length: apertures and conductances of the state as it stands.
  if (!fluid_step(w, net, 0.0)) return done(std::numeric_limits<double>::quiet_NaN());
  double k_est = net.network_permeability(w, along_x);
  if (!(k_est > 0.0)) return done(0.0);
  // Backward Euler steps of 100 diffusion times (L^2 mu phi / (k K_f)) damp
  // every transient by ~1e-3 per step: a few reach the steady state.
  double pore = 0.0;
  for (double v : net.volume) pore += v;
  const double phi = pore / (w.settings.thickness * net.network_area());
  const double len = hi - lo;
  const double dt = 100.0 * len * len * net.params.viscosity * phi / (k_est * net.params.bulk_modulus);
  const double mid = 0.5 * (lo + hi);
  auto mid_flux = [&] {
    double flux = 0.0;
    for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
      if (net.pipe_b[k] < 0) continue;
      auto a = static_cast<std::size_t>(net.pipe_a[k]), b = static_cast<std::size_t>(net.pipe_b[k]);
      double ua = along_x ? net.cx[a] : net.cy[a], ub = along_x ? net.cx[b] : net.cy[b];
      if ((ua < mid) == (ub < mid)) continue;
      double q = net.pipe_conductance[k] * (net.pressure[a] - net.pressure[b]);
      flux += ua < mid ? q : -q;
    }
    return flux;
  };
  double flux = 0.0;
  for (int s = 0; s < 200; ++s) {
    if (!fluid_step(w, net, dt)) return done(std::numeric_limits<double>::quiet_NaN());
    double next = mid_flux();
    bool settled = s > 0 && std::fabs(next - flux) <= 1e-9 * std::fabs(next);
    flux = next;
    if (settled) break;
  }
  // Mean gradient: least squares of P against position over the free domains.
  std::vector<double> us, ps;
  for (std::size_t d = 0; d < n; ++d) {
    if (!std::isnan(net.held[d])) continue;
    us.push_back(along_x ? net.cx[d] : net.cy[d]);
    ps.push_back(net.pressure[d]);
  }
  const double gradient = -fit_slope(us, ps);  // Pa/m, > 0 for flow towards +axis
  const double height = net.network_area() / len;
  if (!(gradient > 0.0) || !(height > 0.0)) return done(0.0);
  return done(flux * net.params.viscosity / (gradient * height));
}

PermeabilityResult permeability_test(const Specimen& specimen, const PermeabilityOptions& o) {
  PermeabilityResult r;
  WorldSettings ws;
  ws.damping = o.damping;
  ws.threads = o.threads;
  ws.track_energy = false;
  auto w = make_world(specimen, ws);
  r.particles = w->particles.size();
  FluidParams params;
  params.viscosity = o.viscosity;
  params.bulk_modulus = o.bulk_modulus;
  params.aperture_force = o.aperture_force;
  // No borehole: a point far outside the specimen lies in no domain.
  params.borehole_x = specimen.walls[kRight] + 10.0 * (specimen.walls[kRight] - specimen.walls[kLeft]);
  params.borehole_y = specimen.walls[kTop] + 10.0 * (specimen.walls[kTop] - specimen.walls[kBottom]);

  // Unloaded: the specimen as made, walls fixed at the genesis box (its
  // small consolidation stress); steps only to settle the contacts.
  r.steps += run_to_equilibrium(*w, 1e-3, 1.0, 100000, 100);
  FluidNetwork unloaded;
  unloaded.params = params;
  w->clear_topology_changed();
  build_fluid_network(*w, o.permeability, unloaded);
  r.unloaded = measure(*w, unloaded);

  // Loaded: servo walls to (sigma_x, sigma_y) until equilibrium, as
  // simulate() confines a scene before it builds the network.
  for (std::size_t k = 0; k < 4; ++k) {
    w->walls.mode[k] = WallMode::servo;
    w->walls.target[k] = k < 2 ? o.sigma_x : o.sigma_y;
  }
  w->invalidate();
  r.steps += run_to_equilibrium(*w, 1e-3, 0.02, 400000, 100);
  r.status = w->health.status;
  if (!w->health.ok()) return r;
  FluidNetwork loaded;
  loaded.params = params;
  w->clear_topology_changed();
  build_fluid_network(*w, o.permeability, loaded);
  r.loaded = measure(*w, loaded);
  // The unloaded network with its w0 and F0, rebuilt on the confined graph.
  rebuild_fluid_network(*w, unloaded);
  r.carried = measure(*w, unloaded);
  for (const PermeabilityState* st : {&r.unloaded, &r.loaded, &r.carried}) {
    if (!std::isfinite(st->darcy_x) || !std::isfinite(st->darcy_y)) r.status = RunStatus::fluid_unstable;
  }
  return r;
}

ElasticTensile elastic_and_tension(const Specimen& specimen, const LabOptions& options,
                                   double elastic_strain) {
  LabOptions elastic = options;
  elastic.elastic_strain = elastic_strain;
  return {uniaxial_test(specimen, elastic), direct_tension_test(specimen, options)};
}

}  // namespace fracmap::engine
