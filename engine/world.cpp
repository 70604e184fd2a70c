#include "engine/world.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "engine/fluid.h"
#include "engine/neighbors.h"
#include "engine/parallel.h"
#include "engine/vec.h"

namespace fracmap::engine {

namespace {

constexpr double kPi = 3.141592653589793;
// Relative margin of the bond break test's bound: ~1e4 times the few
// roundings that separate it from the divided stresses.
constexpr double kBoundMargin = 1e-12;

// 1, -1 or 0, without a branch: a velocity's sign is unpredictable.
inline double sign_of(double v) {
  return static_cast<double>(v > 0.0) - static_cast<double>(v < 0.0);
}

// Relative velocity of b against a at the contact point, split into the
// normal (separating > 0) and tangential components.
struct RelativeMotion {
  double vn, vt;
};

// Velocity arrays are passed raw so that the hot loops keep them in
// registers (see contact_forces).
struct Velocities {
  const double* __restrict vx;
  const double* __restrict vy;
  const double* __restrict omega;
};

inline RelativeMotion relative_motion(const Velocities& v, std::uint32_t i, std::uint32_t j,
                                      double nx, double ny, double la, double lb) {
  double vax = v.vx[i] - v.omega[i] * la * ny;
  double vay = v.vy[i] + v.omega[i] * la * nx;
  double vbx = v.vx[j] + v.omega[j] * lb * ny;
  double vby = v.vy[j] - v.omega[j] * lb * nx;
  double rx = vbx - vax, ry = vby - vay;
  return {rx * nx + ry * ny, -rx * ny + ry * nx};
}

// The arrays a parallel bond's force update reads and writes.
struct BondArrays {
  const double *stiff_n, *stiff_s, *stiff_m, *area, *inertia, *radius, *tensile, *shear;
  const double *inv_area, *r_over_inertia;
  double *fn, *fs, *m;
  std::uint8_t* at_strength;
  SlotLoad* load;
  explicit BondArrays(Bonds& bd)
      : stiff_n(bd.stiff_n.data()), stiff_s(bd.stiff_s.data()), stiff_m(bd.stiff_m.data()),
        area(bd.area.data()), inertia(bd.inertia.data()), radius(bd.radius.data()),
        tensile(bd.tensile_strength.data()), shear(bd.shear_strength.data()),
        inv_area(bd.inv_area.data()), r_over_inertia(bd.r_over_inertia.data()), fn(bd.fn.data()),
        fs(bd.fs.data()), m(bd.m.data()), at_strength(bd.at_strength.data()),
        load(bd.load.data()) {}
};

// Force update of intact bond k between i < j: d the distance from i to j
// (floored above 0), (nx, ny) = (dx, dy)/d. Shared by the contact loop
// (bonded pairs in the pair list, whose contact reuses the normal) and
// bond_forces (the rest), so both give the same bits.
// Returns whether the bond reached its strength (break_bonds breaks it).
inline bool update_bond(const BondArrays& b, std::size_t k, std::uint32_t i, std::uint32_t j,
                        double nx, double ny, double d, double ri, double rj,
                        const Velocities& vel, double h) {
  double gap = d - ri - rj;
  double la = ri + 0.5 * gap, lb = rj + 0.5 * gap;
  RelativeMotion rm = relative_motion(vel, i, j, nx, ny, la, lb);
  // Per-bond constants (area, inertia and their stiffnesses) are fixed at
  // creation; the products are the same as computing them here.
  double fn = b.fn[k] - b.stiff_n[k] * rm.vn * h;
  double fs = b.fs[k] - b.stiff_s[k] * rm.vt * h;
  double mk = b.m[k] - b.stiff_m[k] * (vel.omega[j] - vel.omega[i]) * h;
  b.fn[k] = fn;
  b.fs[k] = fs;
  b.m[k] = mk;
  b.load[k] = {fn * nx - fs * ny, fn * ny + fs * nx, {-mk - la * fs, mk - lb * fs}};
  // Break test: sigma >= sigma_c or tau >= tau_c, with the edge stresses
  // as bond_stress() computes them (for positive strengths the same as a
  // ratio >= 1, without its two divisions). A bound from the reciprocals,
  // with a margin far above their rounding, clears the bonds far from
  // their strength; only the others pay the five divisions, so the
  // outcome is exactly that of the divisions.
  const double am = std::fabs(mk), afs = std::fabs(fs);
  const double s_n = -fn * b.inv_area[k], s_m = am * b.r_over_inertia[k];
  const bool near = s_n + s_m + kBoundMargin * (std::fabs(s_n) + s_m) >= b.tensile[k] ||
                    afs * b.inv_area[k] * (1.0 + kBoundMargin) >= b.shear[k];
  std::uint8_t at = 0;
  if (near) {
    double sigma = -fn / b.area[k] + am * b.radius[k] / b.inertia[k];
    double tau = afs / b.area[k];
    at = sigma >= b.tensile[k] || tau >= b.shear[k];
  }
  b.at_strength[k] = at;
  return at;
}

inline void hash_bytes(std::uint64_t& h, const void* data, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 0x100000001B3ull;
  }
}

template <class T>
void hash_vector(std::uint64_t& h, const std::vector<T>& v) {
  std::uint64_t n = v.size();
  hash_bytes(h, &n, sizeof n);
  if (!v.empty()) hash_bytes(h, v.data(), v.size() * sizeof(T));
}

}  // namespace

World::World(const Material& m, const WorldSettings& s) : material(m), settings(s) {
  if (settings.threads > 1) arena_ = std::make_unique<tbb::task_arena>(settings.threads);
}

World::~World() = default;

void World::update_masses() {
  particles.set_mass(material.density, settings.thickness, settings.mass_scaling);
  needs_rebuild_ = true;
}

void World::configure_walls() {
  walls.stiffness = material.contact_modulus * settings.thickness;
  walls.max_step = 0.02 * min_radius();
}

double World::min_radius() const {
  double r = std::numeric_limits<double>::infinity();
  for (double v : particles.radius) r = std::min(r, v);
  return particles.size() ? r : 0.0;
}

double World::max_radius() const {
  double r = 0.0;
  for (double v : particles.radius) r = std::max(r, v);
  return r;
}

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

void World::remove_particles(const std::vector<std::uint8_t>& keep) {
  std::vector<std::int64_t> map = particles.compact(keep);
  Bonds kept;
  std::size_t n = 0;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (map[bonds.a[k]] < 0 || map[bonds.b[k]] < 0) continue;
    kept.resize(n + 1);
    kept.a[n] = static_cast<std::uint32_t>(map[bonds.a[k]]);
    kept.b[n] = static_cast<std::uint32_t>(map[bonds.b[k]]);
    kept.radius[n] = bonds.radius[k];
    kept.kn[n] = bonds.kn[k];
    kept.ks[n] = bonds.ks[k];
    kept.tensile_strength[n] = bonds.tensile_strength[k];
    kept.shear_strength[n] = bonds.shear_strength[k];
    kept.fn[n] = bonds.fn[k];
    kept.fs[n] = bonds.fs[k];
    kept.m[n] = bonds.m[k];
    kept.intact[n] = bonds.intact[k];
    kept.in_band[n] = bonds.in_band[k];
    kept.update_constants(n, settings.thickness);
    ++n;
  }
  bonds = std::move(kept);
  // Contact history: keep surviving pairs (the order stays sorted).
  Contacts old = std::move(contacts);
  contacts = Contacts{};
  for (std::size_t k = 0; k < old.size(); ++k) {
    if (map[old.a[k]] < 0 || map[old.b[k]] < 0) continue;
    contacts.a.push_back(static_cast<std::uint32_t>(map[old.a[k]]));
    contacts.b.push_back(static_cast<std::uint32_t>(map[old.b[k]]));
    contacts.fs.push_back(old.fs[k]);
  }
  needs_rebuild_ = true;
}

void World::freeze() {
  std::fill(particles.vx.begin(), particles.vx.end(), 0.0);
  std::fill(particles.vy.begin(), particles.vy.end(), 0.0);
  std::fill(particles.omega.begin(), particles.omega.end(), 0.0);
}

std::uint64_t World::run(std::uint64_t n) {
  std::uint64_t done = 0;
  auto body = [&] {
    for (; done < n && health.ok(); ++done) step();
  };
  if (arena_) {
    arena_->execute(body);
  } else {
    body();
  }
  return done;
}

void World::step() {
  if (!health.ok()) return;
  refresh_neighbors();
  if (!health.ok()) return;
  contact_forces();
  bond_forces();
  break_bonds();
  fluid_step();
  if (!health.ok()) return;
  wall_forces();
  gather_forces();
  integrate();
  time += dt;
  steps += 1;
}

// ---- refresh_neighbors / update_contacts --------------------------------

void World::refresh_neighbors() {
  StageTimer timer(profile, Stage::refresh_neighbors);
  if (!needs_rebuild_) return;
  needs_rebuild_ = false;
  rebuilds += 1;
  std::size_t n = particles.size();
  skin_ = settings.skin_ratio * min_radius();
  walls.near_particle.clear();
  walls.near_wall.clear();
  walls.particle_fx.assign(n, 0.0);
  walls.particle_fy.assign(n, 0.0);

  std::vector<std::uint32_t> old_a = std::move(contacts.a), old_b = std::move(contacts.b);
  std::vector<double> old_fs = std::move(contacts.fs);
  std::vector<std::uint8_t> old_touching = std::move(contacts.touching);
  find_pairs(particles, skin_, settings.threads, contacts.a, contacts.b);
  update_contacts(old_a, old_b, old_fs, old_touching);
  bonds.build_incidence(n);
  build_gather_list();

  for (std::size_t i = 0; i < n; ++i) {
    particles.x_ref[i] = particles.x[i];
    particles.y_ref[i] = particles.y[i];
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
  compute_timestep();
}

void World::update_contacts(std::vector<std::uint32_t>& old_a, std::vector<std::uint32_t>& old_b,
                            std::vector<double>& old_fs, std::vector<std::uint8_t>& old_touching) {
  StageTimer timer(profile, Stage::update_contacts);
  std::size_t m = contacts.a.size();
  contacts.fs.assign(m, 0.0);
  contacts.touching.assign(m, 0);
  // Both lists are sorted by (a, b): carry shear history by a linear merge.
  std::size_t o = 0;
  for (std::size_t k = 0; k < m && o < old_a.size(); ++k) {
    while (o < old_a.size() &&
           (old_a[o] < contacts.a[k] || (old_a[o] == contacts.a[k] && old_b[o] < contacts.b[k]))) {
      ++o;
    }
    if (o < old_a.size() && old_a[o] == contacts.a[k] && old_b[o] == contacts.b[k]) {
      contacts.fs[k] = old_fs[o];
      if (o < old_touching.size()) contacts.touching[k] = old_touching[o];
    }
  }
  // Pair -> bond, by the same merge (bonds are sorted by (a, b) too).
  contacts.bond.assign(m, -1);
  std::size_t q = 0;
  for (std::size_t k = 0; k < m && q < bonds.size(); ++k) {
    while (q < bonds.size() &&
           (bonds.a[q] < contacts.a[k] || (bonds.a[q] == contacts.a[k] && bonds.b[q] < contacts.b[k]))) {
      ++q;
    }
    if (q < bonds.size() && bonds.a[q] == contacts.a[k] && bonds.b[q] == contacts.b[k]) {
      contacts.bond[k] = static_cast<std::int32_t>(q);
    }
  }
  // Bonds the pair loop does not see: their pair is beyond the skin.
  std::vector<std::uint8_t> paired(bonds.size(), 0);
  for (std::int32_t b : contacts.bond) {
    if (b >= 0) paired[static_cast<std::size_t>(b)] = 1;
  }
  bonds_outside_pairs_.clear();
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!paired[k]) bonds_outside_pairs_.push_back(static_cast<std::uint32_t>(k));
  }
  contacts.fn.assign(m, 0.0);
  contacts.load.assign(m, SlotLoad{});
  contacts.slip_work.assign(m, 0.0);
  contacts.kn.resize(m);
  const double t = settings.thickness, ec = material.contact_modulus;
  for (std::size_t k = 0; k < m; ++k) {
    contacts.kn[k] = contact_stiffness(particles.radius[contacts.a[k]],
                                       particles.radius[contacts.b[k]], t, ec);
  }
  build_incidence(particles.size(), contacts.a, contacts.b, contacts.first_a, contacts.first_b,
                  contacts.as_b);
}

void World::compute_timestep() {
  const Particles& p = particles;
  std::size_t n = p.size();
  const double t = settings.thickness;
  const double ec = material.contact_modulus;
  const double kap = material.stiffness_ratio;
  const double kap_b = material.bond_stiffness_ratio;
  const double shear_factor = std::max(1.0, 1.0 / kap);
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  // Contacts that touch or could touch before the next rebuild.
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    std::uint32_t i = contacts.a[k], j = contacts.b[k];
    double ri = p.radius[i], rj = p.radius[j];
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    double gap = std::sqrt(dx * dx + dy * dy) - ri - rj;
    if (gap > 0.5 * skin_) continue;
    double kn = contacts.kn[k];
    double ks = kn / kap;
    kt[i] += kn * shear_factor;
    kt[j] += kn * shear_factor;
    kr[i] += ks * ri * ri;
    kr[j] += ks * rj * rj;
  }
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!bonds.intact[k]) continue;
    std::uint32_t i = bonds.a[k], j = bonds.b[k];
    double area = 2.0 * bonds.radius[k] * t;
    double inert = (2.0 / 3.0) * t * bonds.radius[k] * bonds.radius[k] * bonds.radius[k];
    double kn = bonds.kn[k] * area;
    double ks = bonds.ks[k] * area;
    kt[i] += kn * std::max(1.0, 1.0 / kap_b);
    kt[j] += kn * std::max(1.0, 1.0 / kap_b);
    kr[i] += ks * p.radius[i] * p.radius[i] + bonds.kn[k] * inert;
    kr[j] += ks * p.radius[j] * p.radius[j] + bonds.kn[k] * inert;
  }
  for (std::size_t e = 0; e < walls.near_particle.size(); ++e) {
    kt[walls.near_particle[e]] += walls.stiffness;
  }
  double rot = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    // Margin: one more contact may form before the next rebuild.
    kt[i] += ec * t * shear_factor;
    double krot = kr[i] + ec * t / kap * p.radius[i] * p.radius[i];
    rot = std::min(rot, std::sqrt(p.inertia[i] / krot));
  }
  stiffness_mech_ = std::move(kt);
  rotation_critical_ = rot;
  update_fluid_timestep();
}

void World::update_fluid_timestep() {
  const Particles& p = particles;
  std::size_t n = p.size();
  if (stiffness_mech_.size() != n) return;  // before the first neighbour build
  std::vector<double>& kt = stiffness_scratch_;  // reused: this runs every fluid step
  kt = stiffness_mech_;
  // Pore fluid is a spring too (fluid.h); pores shrink and stiffen between
  // rebuilds, so this part is renewed at every fluid step.
  if (fluid) add_fluid_stiffness(*this, *fluid, kt);
  // The square root is monotonic and correctly rounded, so the root of the
  // smallest m/k is the smallest root: one instead of one per particle.
  double ratio = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) ratio = std::min(ratio, p.mass[i] / kt[i]);
  critical_dt = std::min(rotation_critical_, std::sqrt(ratio));
  if (settings.fixed_timestep > 0.0) {
    dt = settings.fixed_timestep;
    if (dt > critical_dt) {
      health.timestep_violations += 1;
      health.fail(RunStatus::timestep_above_critical, steps, dt / critical_dt);
    }
  } else {
    dt = settings.timestep_safety * critical_dt;
  }
}

// ---- contact_forces -------------------------------------------------------

void World::contact_forces() {
  StageTimer timer(profile, Stage::contact_forces);
  const Particles& p = particles;
  Contacts& c = contacts;
  const double inv_kappa = 1.0 / material.stiffness_ratio;
  const double mu = material.friction;
  const double h = dt;
  const double limit = settings.overlap_limit;
  std::atomic<std::uint64_t> over{0};
  std::atomic<bool> over_any{false};
  std::atomic<bool> changed{false};
  std::atomic<bool> at_strength{false};
  // Raw, non-aliasing pointers: a store through std::vector<uint8_t> may
  // alias anything, so without them every touching[] write reloads every
  // array. The arithmetic is unchanged (same bits).
  const BondArrays bond_arrays(bonds);
  parallel_for_range(c.size(), settings.threads, [&](std::size_t begin, std::size_t end) {
    const BondArrays bond_out = bond_arrays;
    const double* __restrict rad = p.radius.data();
    const double* __restrict px = p.x.data();
    const double* __restrict py = p.y.data();
    const Velocities vel{p.vx.data(), p.vy.data(), p.omega.data()};
    const std::uint32_t* __restrict ca = c.a.data();
    const std::uint32_t* __restrict cb = c.b.data();
    const std::int32_t* __restrict cbond = c.bond.data();
    const double* __restrict ckn = c.kn.data();
    const std::uint8_t* __restrict intact = bonds.intact.data();
    std::uint8_t* __restrict touching = c.touching.data();
    double* __restrict cfn = c.fn.data();
    double* __restrict cfs = c.fs.data();
    SlotLoad* __restrict cload = c.load.data();
    double* __restrict cslip = c.slip_work.data();
    bool local_changed = false, local_at = false;
    std::uint64_t local_over = 0;
    for (std::size_t k = begin; k < end; ++k) {
      std::uint32_t i = ca[k], j = cb[k];
      double ri = rad[i], rj = rad[j];
      double dx = px[j] - px[i], dy = py[j] - py[i];
      double d2 = dx * dx + dy * dy;
      double reach = ri + rj;
      const bool unbonded = cbond[k] < 0 || !intact[static_cast<std::size_t>(cbond[k])];
      const bool apart = d2 >= reach * reach;
      // One square root and one normal serve the bond and the contact.
      double d = unbonded && apart ? 0.0 : std::sqrt(d2);
      double nx = 0.0, ny = 0.0;
      if (!unbonded) {
        // The pair's parallel bond, with its pair (same arithmetic as
        // bond_forces for the bonds beyond the skin).
        const double db = d > 0.0 ? d : 1e-300;
        nx = dx / db;
        ny = dy / db;
        local_at |= update_bond(bond_out, static_cast<std::size_t>(cbond[k]), i, j, nx, ny, db,
                                ri, rj, vel, h);
      }
      if (apart) {
        // A pair apart with no shear history already holds zeros.
        if (!touching[k] && cfs[k] == 0.0) continue;
        // A pair that never had a bond leaves the pore graph when it opens;
        // a broken one stays in it (an open pair, fluid_graph.h).
        if (touching[k] && cbond[k] < 0) local_changed = true;
        touching[k] = 0;
        cfn[k] = 0.0;
        cfs[k] = 0.0;
        cload[k] = SlotLoad{};
        cslip[k] = 0.0;
        continue;
      }
      double overlap = reach - d;
      double rmin = std::min(ri, rj);
      if (overlap > limit * rmin || !(d > 0.0)) {
        local_over += 1;
        if (!(d > 0.0)) d = 1e-300;
      }
      if (unbonded) {
        nx = dx / d;
        ny = dy / d;
      }
      double la = ri - 0.5 * overlap, lb = rj - 0.5 * overlap;
      RelativeMotion rm = relative_motion(vel, i, j, nx, ny, la, lb);
      ContactLaw law{ckn[k], ckn[k] * inv_kappa, mu};
      ContactResult r = contact_law(law, overlap, rm.vt, cfs[k], h);
      if (!touching[k] && cbond[k] < 0) local_changed = true;
      touching[k] = 1;
      cfn[k] = r.fn;
      cfs[k] = r.fs;
      cslip[k] = r.slip_work;
      cload[k] = {r.fn * nx - r.fs * ny, r.fn * ny + r.fs * nx, {-la * r.fs, -lb * r.fs}};
    }
    if (local_changed) changed.store(true, std::memory_order_relaxed);
    if (local_at) at_strength.store(true, std::memory_order_relaxed);
    if (local_over) {
      over.fetch_add(local_over, std::memory_order_relaxed);
      over_any.store(true, std::memory_order_relaxed);
    }
  }, settings.grain);
  if (settings.track_energy) {
    energy.friction += deterministic_sum(c.size(), settings.threads,
                                         [&](std::size_t k) { return c.slip_work[k]; });
  }
  bonds_at_strength_ = at_strength.load();
  if (changed.load()) topology_changed_ = true;
  if (over_any.load()) {
    health.excessive_overlap += over.load();
    health.fail(RunStatus::excessive_overlap, steps, limit);
  }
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

// ---- fluid_step -----------------------------------------------------------

void World::fluid_step() {
  StageTimer timer(profile, Stage::fluid_step);
  if (!fluid) return;
  if (!engine::fluid_step(*this, *fluid, dt)) {
    health.fail(RunStatus::fluid_unstable, steps, 0.0);
  }
}

// ---- wall_forces ----------------------------------------------------------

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

// ---- gather_forces --------------------------------------------------------

// Each particle's slots in the gather's order: its contacts as a, as b,
// then its bonds as a, as b (the order of the sums, so of their bits).
void World::build_gather_list() {
  const std::size_t n = particles.size();
  const Contacts& c = contacts;
  const Bonds& bd = bonds;
  // Two bits of each entry are flags: 2^30 slots of each kind at most (a
  // pair list of ~70 GB).
  if (c.size() >= (std::size_t{1} << 30) || bd.size() >= (std::size_t{1} << 30)) {
    throw std::length_error("fracmap: more than 2^30 contacts or bonds");
  }
  gather_first_.assign(n + 1, 0);
  gather_slot_.clear();
  gather_slot_.reserve(2 * (c.size() + bd.size()));
  auto add = [&](std::uint32_t slot, std::uint32_t flags) {
    gather_slot_.push_back(slot << 2 | flags);
  };
  for (std::size_t i = 0; i < n; ++i) {
    gather_first_[i] = static_cast<std::uint32_t>(gather_slot_.size());
    for (std::uint32_t s = c.first_a[i]; s < c.first_a[i + 1]; ++s) add(s, 0);
    for (std::uint32_t s = c.first_b[i]; s < c.first_b[i + 1]; ++s) add(c.as_b[s], kGatherOnB);
    for (std::uint32_t s = bd.first_a[i]; s < bd.first_a[i + 1]; ++s) add(s, kGatherBond);
    for (std::uint32_t s = bd.first_b[i]; s < bd.first_b[i + 1]; ++s) {
      add(bd.as_b[s], kGatherBond | kGatherOnB);
    }
  }
  gather_first_[n] = static_cast<std::uint32_t>(gather_slot_.size());
}

void World::gather_forces() {
  StageTimer timer(profile, Stage::gather_forces);
  Particles& p = particles;
  const bool has_walls = !walls.particle_fx.empty();
  parallel_for_range(p.size(), settings.threads, [&](std::size_t begin, std::size_t end) {
    const double* __restrict ext_fx = p.ext_fx.data();
    const double* __restrict ext_fy = p.ext_fy.data();
    const double* __restrict wall_fx = walls.particle_fx.data();
    const double* __restrict wall_fy = walls.particle_fy.data();
    const std::uint32_t* __restrict first = gather_first_.data();
    const std::uint32_t* __restrict slot = gather_slot_.data();
    const SlotLoad* __restrict cload = contacts.load.data();
    const SlotLoad* __restrict bload = bonds.load.data();
    double* __restrict out_fx = p.fx.data();
    double* __restrict out_fy = p.fy.data();
    double* __restrict out_m = p.moment.data();
    // One loop over a particle's slots, the side picked by arithmetic, not
    // by a branch: four short loops of varying length cost 2.3 mispredicted
    // branches per particle. On a the force counts negative; fx + (-1 * f)
    // is exactly fx - f.
    const double side_sign[2] = {-1.0, 1.0};
    for (std::size_t i = begin; i < end; ++i) {
      double fx = ext_fx[i], fy = ext_fy[i], m = 0.0;
      if (has_walls) {
        fx += wall_fx[i];
        fy += wall_fy[i];
      }
      for (std::uint32_t s = first[i]; s < first[i + 1]; ++s) {
        const std::uint32_t e = slot[s];
        const SlotLoad& l = ((e & kGatherBond) ? bload : cload)[e >> 2];
        const std::uint32_t on_b = e & kGatherOnB;
        fx += side_sign[on_b] * l.fx;
        fy += side_sign[on_b] * l.fy;
        m += l.m[on_b];
      }
      out_fx[i] = fx;
      out_fy[i] = fy;
      out_m[i] = m;
    }
  }, settings.grain);
}

// ---- integrate ------------------------------------------------------------

void World::integrate() {
  StageTimer timer(profile, Stage::integrate);
  Particles& p = particles;
  const double h = dt;
  const double a = settings.damping;
  const double limit2 = 0.25 * skin_ * skin_;
  const bool track = settings.track_energy;
  std::atomic<bool> moved{false};
  std::atomic<bool> bad{false};
  std::size_t n = p.size();
  const bool has_fluid = fluid != nullptr;
  // Advances [begin, end); with track, adds the damping, kinetic and fluid
  // work terms of the range in particle order.
  auto advance = [&](std::size_t begin, std::size_t end, bool with_energy, double& damp,
                     double& kin, double& fw) {
    const double* __restrict mass = p.mass.data();
    const double* __restrict inert = p.inertia.data();
    const double* __restrict pfx = p.fx.data();
    const double* __restrict pfy = p.fy.data();
    const double* __restrict pm = p.moment.data();
    const double* __restrict ext_fx = p.ext_fx.data();
    const double* __restrict ext_fy = p.ext_fy.data();
    const double* __restrict x_ref = p.x_ref.data();
    const double* __restrict y_ref = p.y_ref.data();
    const std::uint8_t* __restrict fixed = p.fixed.data();
    double* __restrict pvx = p.vx.data();
    double* __restrict pvy = p.vy.data();
    double* __restrict pw = p.omega.data();
    double* __restrict px = p.x.data();
    double* __restrict py = p.y.data();
    double* __restrict prot = p.rot.data();
    bool range_moved = false, range_bad = false;
    for (std::size_t i = begin; i < end; ++i) {
      double m = mass[i], inertia = inert[i];
      double vx0 = pvx[i], vy0 = pvy[i], w0 = pw[i];
      double fx = pfx[i], fy = pfy[i], mz = pm[i];
      double dfx = -a * std::fabs(fx) * sign_of(vx0);
      double dfy = -a * std::fabs(fy) * sign_of(vy0);
      double dmz = -a * std::fabs(mz) * sign_of(w0);
      double vx1 = vx0, vy1 = vy0, w1 = w0;
      if (!fixed[i]) {
        vx1 = vx0 + (fx + dfx) / m * h;
        vy1 = vy0 + (fy + dfy) / m * h;
        w1 = w0 + (mz + dmz) / inertia * h;
      }
      pvx[i] = vx1;
      pvy[i] = vy1;
      pw[i] = w1;
      double x1 = px[i] + vx1 * h, y1 = py[i] + vy1 * h;
      px[i] = x1;
      py[i] = y1;
      prot[i] += w1 * h;
      if (!std::isfinite(x1) || !std::isfinite(y1) || !std::isfinite(w1)) range_bad = true;
      double ddx = x1 - x_ref[i], ddy = y1 - y_ref[i];
      if (ddx * ddx + ddy * ddy > limit2) range_moved = true;
      if (with_energy && !fixed[i]) {
        damp += -(dfx * (vx0 + vx1) + dfy * (vy0 + vy1) + dmz * (w0 + w1)) * 0.5 * h;
        kin += 0.5 * (m * (vx0 * vx1 + vy0 * vy1) + inertia * w0 * w1);
        if (has_fluid) fw += (ext_fx[i] * (vx0 + vx1) + ext_fy[i] * (vy0 + vy1)) * 0.5 * h;
      }
    }
    if (range_moved) moved.store(true, std::memory_order_relaxed);
    if (range_bad) bad.store(true, std::memory_order_relaxed);
  };
  if (track) {
    // Block sums, combined in block order: the totals are identical at any
    // thread count.
    std::size_t blocks = (n + kReduceBlock - 1) / kReduceBlock;
    std::vector<double> damp_sum(blocks, 0.0), kin_sum(blocks, 0.0), fluid_sum(blocks, 0.0);
    parallel_for_each(blocks, settings.threads, [&](std::size_t b) {
      double ds = 0.0, ks = 0.0, fs = 0.0;
      advance(b * kReduceBlock, std::min(n, (b + 1) * kReduceBlock), true, ds, ks, fs);
      damp_sum[b] = ds;
      kin_sum[b] = ks;
      fluid_sum[b] = fs;
    }, 1);
    double ds = 0.0, ks = 0.0, fs = 0.0;
    for (std::size_t b = 0; b < blocks; ++b) {
      ds += damp_sum[b];
      ks += kin_sum[b];
      fs += fluid_sum[b];
    }
    energy.damping += ds;
    energy.fluid_work += fs;
    kinetic_now_ = ks;
  } else {
    parallel_for_range(n, settings.threads, [&](std::size_t begin, std::size_t end) {
      double d = 0.0, k = 0.0, f = 0.0;
      advance(begin, end, false, d, k, f);
    }, settings.grain);
  }
  if (bad.load()) {
    health.non_finite += 1;
    health.fail(RunStatus::non_finite, steps, 0.0);
  }

  // Walls: servo or prescribed motion, then boundary work.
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
    if (std::fabs(walls.pos[ws] - walls.pos_ref[ws]) > 0.5 * skin_) moved.store(true);
  }
  if (moved.load()) needs_rebuild_ = true;
}

// ---- queries --------------------------------------------------------------

double World::unbalanced_force_ratio() {
  const Particles& p = particles;
  // Particles with prescribed motion carry reactions, not imbalance.
  std::size_t free_count = 0;
  for (std::uint8_t f : p.fixed) free_count += f ? 0 : 1;
  double unbalanced = deterministic_sum(p.size(), settings.threads, [&](std::size_t i) {
    return p.fixed[i] ? 0.0 : std::sqrt(p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i]);
  });
  const Contacts& c = contacts;
  double contact = deterministic_sum(c.size(), settings.threads, [&](std::size_t k) {
    return std::sqrt(c.load[k].fx * c.load[k].fx + c.load[k].fy * c.load[k].fy);
  });
  std::size_t touching = 0;
  for (std::uint8_t v : c.touching) touching += v;
  if (touching == 0 || contact <= 0.0) return 0.0;
  if (free_count == 0) return 0.0;
  return (unbalanced / static_cast<double>(free_count)) / (contact / static_cast<double>(touching));
}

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

std::vector<int> World::coordination() {
  if (needs_rebuild_) refresh_neighbors();
  std::vector<int> n(particles.size(), 0);
  const Particles& p = particles;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    std::uint32_t i = contacts.a[k], j = contacts.b[k];
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    double reach = p.radius[i] + p.radius[j];
    if (dx * dx + dy * dy < reach * reach) {
      n[i] += 1;
      n[j] += 1;
    }
  }
  return n;
}

std::uint64_t World::state_hash() const {
  std::uint64_t h = 0xCBF29CE484222325ull;
  const Particles& p = particles;
  for (const auto* v : {&p.x, &p.y, &p.vx, &p.vy, &p.rot, &p.omega, &p.fx, &p.fy, &p.moment}) {
    hash_vector(h, *v);
  }
  hash_vector(h, bonds.fn);
  hash_vector(h, bonds.fs);
  hash_vector(h, bonds.m);
  hash_vector(h, bonds.intact);
  hash_vector(h, contacts.fs);
  hash_bytes(h, walls.pos.data(), sizeof(double) * 4);
  hash_bytes(h, &time, sizeof time);
  std::uint64_t nc = cracks.size();
  hash_bytes(h, &nc, sizeof nc);
  for (const Crack& c : cracks) {
    hash_bytes(h, &c.time, sizeof c.time);
    hash_bytes(h, &c.bond, sizeof c.bond);
  }
  return h;
}

}  // namespace fracmap::engine
