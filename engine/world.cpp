#include "engine/world.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

#include <oneapi/tbb/task_arena.h>

#include "engine/fluid_coupling.h"
#include "engine/neighbors.h"
#include "engine/parallel.h"

namespace fracmap::engine {

// The intra-run thread arena; behind a pointer so that world.h does not
// pull TBB into every target above the engine.
struct World::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

namespace {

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
  if (settings.threads > 1) arena_ = std::make_unique<Arena>(settings.threads);
}

World::~World() = default;

void World::update_masses() {
  particles.set_mass(material.density, settings.thickness, settings.mass_scaling);
  needs_rebuild_ = true;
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
    arena_->arena.execute(body);
  } else {
    body();
  }
  return done;
}

// ---- the step -------------------------------------------------------------
// Stages in order, each in its concept's file:
//   refresh_neighbors  world.cpp (pairs: neighbors.cpp; contacts, walls, time step)
//   contact_forces     contacts.cpp (contact law: contacts.h; bonded pairs: bond_law.h)
//   bond_forces        bonds.cpp (bonds beyond the skin)
//   break_bonds        bonds.cpp
//   fluid_step         fluid_flow.cpp (through fluid_coupling.h)
//   wall_forces        walls.cpp
//   gather_forces      integrate.cpp
//   integrate          integrate.cpp (the walls' motion: walls.cpp)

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

void World::refresh_neighbors() {
  StageTimer timer(profile, Stage::refresh_neighbors);
  if (!needs_rebuild_) return;
  needs_rebuild_ = false;
  rebuilds += 1;
  std::size_t n = particles.size();
  skin_ = settings.skin_ratio * min_radius();
  std::vector<std::uint32_t> old_a = std::move(contacts.a), old_b = std::move(contacts.b);
  std::vector<double> old_fs = std::move(contacts.fs);
  std::vector<std::uint8_t> old_touching = std::move(contacts.touching);
  std::vector<std::int8_t> old_joint = std::move(contacts.joint);
  std::vector<double> old_un = std::move(contacts.un);
  find_pairs(particles, skin_, settings.threads, contacts.a, contacts.b);
  update_contacts(old_a, old_b, old_fs, old_touching, old_joint, old_un);
  bonds.build_incidence(n);
  build_gather_list();

  for (std::size_t i = 0; i < n; ++i) {
    particles.x_ref[i] = particles.x[i];
    particles.y_ref[i] = particles.y[i];
  }
  find_near_walls();
  compute_timestep();
}

// The pore fluid's stage: the network is the fluid's (fluid_flow.cpp); the
// world only times it and records a failure.
void World::fluid_step() {
  StageTimer timer(profile, Stage::fluid_step);
  if (!fluid) return;
  if (!engine::fluid_step(*this, *fluid, dt)) {
    health.fail(RunStatus::fluid_unstable, steps, 0.0);
  }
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
  if (!joints_.empty()) hash_vector(h, contacts.un);  // none without joints: same hashes as before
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
