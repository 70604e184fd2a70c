#pragma once
// A confined block with a band of broken bonds through its centre and a
// fluid network on it: the rig of the band benches (opening_threshold,
// dilatant_hardening; decisions 0020, 0023). A 50 x 50 mm lab-fast
// specimen (r_min 0.5 mm), servo walls at (sigma_x, sigma_y).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>

#include "engine/fluid.h"
#include "engine/genesis.h"
#include "engine/materials.h"
#include "engine/prefracture.h"
#include "engine/vec.h"
#include "engine/world.h"

namespace band_rig {

namespace fe = fracmap::engine;

struct Settings {
  double sigma_x = 4e6, sigma_y = 2e6;  // Pa, wall stresses: left/right (sigma_H), top/bottom
  std::uint64_t seed = 4;               // the packing's genesis seed
  double thickness = 2.5e-3;            // m, the band's width
  double friction = -1.0;               // -, contact friction once confined (< 0: the material's)
};

struct Rig {
  std::unique_ptr<fe::World> w;
  std::unique_ptr<fe::FluidNetwork> net;
  fe::PreFracture band;
  double cx = 0.0, cy = 0.0;  // m, band centre
  double ux = 0.0, uy = 0.0;  // band direction
  double sigma_n = 0.0;       // Pa
};

// The block confined to equilibrium with its band at theta (rad), then the
// saturated network (viscosity Pa s; beta > 0: the band's pipes get the
// residual aperture times beta, 0: the rock's). False if confinement failed.
inline bool make_rig(const Settings& set, double theta, double viscosity, double beta, Rig& rig) {
  static std::map<std::uint64_t, fe::Specimen> specimens;  // genesis once per seed
  auto found = specimens.find(set.seed);
  if (found == specimens.end()) {
    fe::SpecimenSpec s;
    s.width = s.height = 0.05;
    s.radius_min = 0.5e-3;
    s.seed = set.seed;
    found = specimens.emplace(set.seed, fe::make_specimen(fe::find_calibrated("lab", "fast")->micro, s)).first;
  }
  const fe::Specimen& sp = found->second;
  fe::WorldSettings ws;
  rig.w = fe::make_world(sp, ws);
  fe::World& w = *rig.w;
  rig.cx = 0.5 * (sp.walls[fe::kLeft] + sp.walls[fe::kRight]);
  rig.cy = 0.5 * (sp.walls[fe::kBottom] + sp.walls[fe::kTop]);
  rig.band.theta = theta;
  rig.band.distance = 0.0;
  rig.band.half_length = 0.02;
  rig.band.thickness = set.thickness;
  for (std::size_t k = 0; k < w.bonds.size(); ++k) {
    const std::uint32_t a = w.bonds.a[k], b = w.bonds.b[k];
    double mx = 0.5 * (w.particles.x[a] + w.particles.x[b]);
    double my = 0.5 * (w.particles.y[a] + w.particles.y[b]);
    if (fe::in_band(rig.band, rig.cx, rig.cy, mx, my)) w.bonds.intact[k] = 0;
  }
  for (std::size_t k = 0; k < 4; ++k) {
    w.walls.mode[k] = fe::WallMode::servo;
    w.walls.target[k] = k < 2 ? set.sigma_x : set.sigma_y;
  }
  w.invalidate();
  fe::run_to_equilibrium(w, 1e-3, 0.02, 200000, 100);
  if (!w.health.ok()) return false;
  if (set.friction >= 0.0) w.material.friction = set.friction;  // unbonded pairs only: the rock's bonds hold
  rig.net = std::make_unique<fe::FluidNetwork>();
  fe::FluidNetwork& net = *rig.net;
  net.params.viscosity = viscosity;
  net.params.bulk_modulus = 2e9;
  net.params.borehole_x = 10.0;  // no borehole
  net.params.borehole_y = 10.0;
  if (beta > 0.0) {
    rig.band.aperture_ratio = beta;
    net.params.bands = {rig.band};
    net.params.band_origin_x = rig.cx;
    net.params.band_origin_y = rig.cy;
  }
  fe::build_fluid_network(w, 1e-15, net);
  w.fluid = &net;
  w.clear_topology_changed();
  w.compute_timestep();
  rig.ux = std::cos(theta);
  rig.uy = std::sin(theta);
  rig.sigma_n = set.sigma_y + (set.sigma_x - set.sigma_y) * std::sin(theta) * std::sin(theta);
  return true;
}

// Distance of domain d from the band's centre along the band, m.
inline double along(const Rig& rig, std::size_t d) {
  return std::fabs(fe::band_point(rig.band, rig.cx, rig.cy, rig.net->cx[d], rig.net->cy[d]).along);
}

// Holds the pore nearest the band's centre and the band's pores within
// source_half of it along the band at p (Pa). Again each step: a rebuild
// renumbers the pores and clears `held`.
inline void hold(Rig& rig, double source_half, double p) {
  fe::FluidNetwork& net = *rig.net;
  if (net.held.size() != net.domain_count()) {
    net.held.assign(net.domain_count(), std::numeric_limits<double>::quiet_NaN());
  }
  std::size_t nearest = 0;
  double best = 1e300;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    double dist = fe::length(net.cx[d] - rig.cx, net.cy[d] - rig.cy);
    if (dist < best) {
      best = dist;
      nearest = d;
    }
    if (along(rig, d) < source_half && fe::in_band(rig.band, rig.cx, rig.cy, net.cx[d], net.cy[d])) {
      net.held[d] = p;
    }
  }
  net.held[nearest] = p;
}

// Mean normal force of the touching pairs with both disks in the band and
// their midpoint 2-8 mm from its centre along it, N.
inline double band_contact_force(const Rig& rig) {
  const fe::World& w = *rig.w;
  const fe::Particles& p = w.particles;
  double sum = 0.0;
  int n = 0;
  for (std::size_t c = 0; c < w.contacts.size(); ++c) {
    if (!w.contacts.touching[c]) continue;
    const std::uint32_t a = w.contacts.a[c], b = w.contacts.b[c];
    if (!fe::in_band(rig.band, rig.cx, rig.cy, p.x[a], p.y[a]) || !fe::in_band(rig.band, rig.cx, rig.cy, p.x[b], p.y[b])) {
      continue;
    }
    const double mx = 0.5 * (p.x[a] + p.x[b]), my = 0.5 * (p.y[a] + p.y[b]);
    const double s_along = std::fabs(fe::band_point(rig.band, rig.cx, rig.cy, mx, my).along);
    if (s_along < 2e-3 || s_along > 8e-3) continue;
    sum += w.contacts.fn[c];
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

// The band's two sides: the centroids of the disks with 0.5 L_t + 0.5 mm <
// |across| < 0.5 L_t + 4 mm and |along| < 10 mm, above and below the band.
// Their relative displacement between two states, along the band, is its
// slip and, across it, its opening.
struct Sides {
  double ux = 0.0, uy = 0.0, lx = 0.0, ly = 0.0;
};

inline Sides band_sides(const Rig& rig) {
  const fe::Particles& p = rig.w->particles;
  Sides s;
  int nu = 0, nl = 0;
  const double inner = 0.5 * rig.band.thickness + 0.5e-3, outer = 0.5 * rig.band.thickness + 4e-3;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const fe::BandPoint b = fe::band_point(rig.band, rig.cx, rig.cy, p.x[i], p.y[i]);
    if (std::fabs(b.along) > 10e-3 || std::fabs(b.across) < inner || std::fabs(b.across) > outer) continue;
    if (b.across > 0) {
      s.ux += p.x[i];
      s.uy += p.y[i];
      ++nu;
    } else {
      s.lx += p.x[i];
      s.ly += p.y[i];
      ++nl;
    }
  }
  if (nu > 0) s.ux /= nu, s.uy /= nu;
  if (nl > 0) s.lx /= nl, s.ly /= nl;
  return s;
}

// Slip (along the band) and opening (across) of `now` relative to `before`, m.
struct Motion {
  double slip = 0.0, opening = 0.0;
};

inline Motion motion(const Rig& rig, const Sides& before, const Sides& now) {
  const double dx = (now.ux - now.lx) - (before.ux - before.lx), dy = (now.uy - now.ly) - (before.uy - before.ly);
  return {dx * rig.ux + dy * rig.uy, -dx * rig.uy + dy * rig.ux};
}

}  // namespace band_rig
