#include "engine/bonds.h"

#include <algorithm>
#include <cmath>

#include "engine/bond_law.h"
#include "engine/neighbors.h"
#include "engine/world.h"

namespace fracmap::engine {

std::size_t Bonds::intact_count() const {
  std::size_t n = 0;
  for (std::uint8_t v : intact) n += v;
  return n;
}

void Bonds::resize(std::size_t n) {
  for (auto* v : {&a, &b}) v->resize(n, 0);
  for (auto* v : {&radius, &kn, &ks, &tensile_strength, &shear_strength, &fn, &fs, &m,
                  &stiff_n, &stiff_s, &stiff_m, &area, &inertia, &inv_area, &r_over_inertia}) {
    v->resize(n, 0.0);
  }
  load.resize(n);
  intact.resize(n, 0);
  at_strength.resize(n, 0);
  in_band.resize(n, 0);
}

void Bonds::update_constants(std::size_t k, double thickness) {
  double r = radius[k];
  area[k] = 2.0 * r * thickness;
  inertia[k] = (2.0 / 3.0) * thickness * r * r * r;
  stiff_n[k] = kn[k] * area[k];
  stiff_s[k] = ks[k] * area[k];
  stiff_m[k] = kn[k] * inertia[k];
  inv_area[k] = 1.0 / area[k];
  r_over_inertia[k] = r / inertia[k];
}

void Bonds::build_incidence(std::size_t n_particles) {
  fracmap::engine::build_incidence(n_particles, a, b, first_a, first_b, as_b);
}


// ---- the world's bonds: creation and the bond stages -----------------------

namespace {
constexpr double kPi = 3.141592653589793;
}  // namespace

void World::add_bond(std::uint32_t a, std::uint32_t b, double tensile_strength,
                     double shear_strength) {
  if (a > b) std::swap(a, b);
  std::size_t k = bonds.size();
  bonds.resize(k + 1);
  double ra = particles.radius[a], rb = particles.radius[b];
  bonds.a[k] = a;
  bonds.b[k] = b;
  bonds.radius[k] = material.bond_radius_ratio * std::min(ra, rb);
  bonds.kn[k] = material.bond_modulus / (ra + rb);
  bonds.ks[k] = bonds.kn[k] / material.bond_stiffness_ratio;
  bonds.tensile_strength[k] = tensile_strength;
  bonds.shear_strength[k] = shear_strength;
  bonds.intact[k] = 1;
  bonds.update_constants(k, settings.thickness);
  needs_rebuild_ = true;
}

// ---- bond_forces / break_bonds --------------------------------------------

// Intact bonds whose pair is not in the pair list (stretched past the
// skin); the others are updated in contact_forces with their pair.
void World::bond_forces() {
  StageTimer timer(profile, Stage::bond_forces);
  const Particles& p = particles;
  Bonds& bd = bonds;
  const double h = dt;
  const BondArrays arrays(bd);
  const Velocities vel{p.vx.data(), p.vy.data(), p.omega.data()};
  bool at = false;
  for (std::uint32_t k : bonds_outside_pairs_) {
    if (!bd.intact[k]) continue;
    std::uint32_t i = bd.a[k], j = bd.b[k];
    // A joint bond carries no moment and its forces are in the joint's
    // frame: stretched past the skin, it is taken as broken.
    if (!joints_.empty() && joint_code(joints_, p.x[i], p.y[i], p.x[j], p.y[j]) >= 0) {
      bd.at_strength[k] = 1;
      at = true;
      continue;
    }
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    double d = std::sqrt(dx * dx + dy * dy);
    if (!(d > 0.0)) d = 1e-300;
    at |= update_bond(arrays, k, i, j, dx / d, dy / d, d, p.radius[i], p.radius[j], vel, h);
  }
  if (at) bonds_at_strength_ = true;
}

void World::break_bonds() {
  StageTimer timer(profile, Stage::break_bonds);
  // Most steps break nothing: the bond updates said whether any bond is at strength.
  if (!bonds_at_strength_) return;
  Bonds& bd = bonds;
  const Particles& p = particles;
  const double t = settings.thickness;
  for (std::size_t k = 0; k < bd.size(); ++k) {
    if (!bd.intact[k] || !bd.at_strength[k]) continue;
    std::uint32_t i = bd.a[k], j = bd.b[k];
    double r = bd.radius[k];
    double area = 2.0 * r * t;
    double inert = (2.0 / 3.0) * t * r * r * r;
    BondStress s = bond_stress(bd.fn[k], bd.fs[k], bd.m[k], r, t);
    CrackType type = s.sigma / bd.tensile_strength[k] >= s.tau / bd.shear_strength[k]
                         ? CrackType::tensile
                         : CrackType::shear;
    double strain = 0.5 * bd.fn[k] * bd.fn[k] / (bd.kn[k] * area) +
                    0.5 * bd.fs[k] * bd.fs[k] / (bd.ks[k] * area) +
                    0.5 * bd.m[k] * bd.m[k] / (bd.kn[k] * inert);
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    double d = std::sqrt(dx * dx + dy * dy);
    double gap = d - p.radius[i] - p.radius[j];
    double frac = d > 0.0 ? (p.radius[i] + 0.5 * gap) / d : 0.5;
    Crack cr{};
    cr.time = time;
    cr.x = p.x[i] + frac * dx;
    cr.y = p.y[i] + frac * dy;
    cr.angle = std::atan2(dy, dx) + 0.5 * kPi;
    // A joint bond breaks along its joint.
    if (const std::int8_t code = joints_.empty() ? std::int8_t{-1}
                                                 : joint_code(joints_, p.x[i], p.y[i], p.x[j], p.y[j]);
        code >= 0) {
      const Joint& J = joints_[static_cast<std::size_t>(code >> 1)];
      cr.angle = std::atan2(J.ty, J.tx);
      if (cr.angle < -0.5 * kPi) cr.angle += kPi;
    }
    if (cr.angle > 0.5 * kPi) cr.angle -= kPi;
    cr.size = 2.0 * r;
    cr.energy = strain;
    cr.a = i;
    cr.b = j;
    cr.bond = static_cast<std::uint32_t>(k);
    cr.type = type;
    cr.in_band = bd.in_band[k];
    cracks.push_back(cr);
    energy.released += strain;
    bd.intact[k] = 0;
    bd.fn[k] = bd.fs[k] = bd.m[k] = 0.0;
    bd.load[k] = SlotLoad{};
    bd.at_strength[k] = 0;
  }
}

}  // namespace fracmap::engine
