// Golden values (LAMMPS manner): small deterministic scenes, one per law
// and one coupled, run for a fixed number of steps at 1 and 2 threads; the
// state's hash and a short table of forces, energies and pressures must
// equal, to the bit, the values stored in tests/engine/golden/<scene>.txt.
// A refactoring changes none of them; a physics change changes some, and
// the failure names the quantity that moved.
//
// Regenerating is deliberate: FRACMAP_REGENERATE_GOLDEN=1 ctest -R Golden
// (or the test binary with that variable) rewrites the files from the
// current code. It is legitimate only together with a bump of
// FRACMAP_MODEL_VERSION (CMakeLists.txt): the files record the model
// version they were made under, and a file from another version fails.
// docs/decisions/0025-architecture.md.
#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/fluid.h"
#include "engine/genesis.h"
#include "engine/materials.h"
#include "engine/world.h"

namespace fe = fracmap::engine;

namespace {

// One stored quantity: its text as written (hex bits for doubles, so the
// comparison is exact; the decimal is for the reader).
struct Table {
  std::vector<std::pair<std::string, std::string>> rows;

  void add(const std::string& key, double v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%-.17g 0x%016" PRIx64, v, std::bit_cast<std::uint64_t>(v));
    rows.emplace_back(key, buf);
  }
  void add(const std::string& key, std::uint64_t v) { rows.emplace_back(key, std::to_string(v)); }
  void add_hash(const std::string& key, std::uint64_t v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "0x%016" PRIx64, v);
    rows.emplace_back(key, buf);
  }
};

std::uint64_t fnv(std::uint64_t h, const void* data, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 0x100000001B3ull;
  }
  return h;
}

template <class T>
std::uint64_t hash_of(const std::vector<T>& v) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  return v.empty() ? h : fnv(h, v.data(), v.size() * sizeof(T));
}

// Serial sums in index order: the same bits wherever they run.
double sum_abs(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += std::fabs(x);
  return s;
}

double max_abs(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s = std::fmax(s, std::fabs(x));
  return s;
}

// The mechanical quantities of a world after its run.
void add_world(Table& t, fe::World& w) {
  t.add("steps", w.steps);
  t.add_hash("state_hash", w.state_hash());
  t.add("health_status", static_cast<std::uint64_t>(w.health.status));
  t.add("time_s", w.time);
  t.add("dt_s", w.dt);
  t.add("critical_dt_s", w.critical_dt);
  t.add("rebuilds", w.rebuilds);
  std::uint64_t tensile = 0, touching = 0;
  for (const fe::Crack& c : w.cracks) tensile += c.type == fe::CrackType::tensile;
  for (std::uint8_t v : w.contacts.touching) touching += v;
  t.add("cracks", static_cast<std::uint64_t>(w.cracks.size()));
  t.add("cracks_tensile", tensile);
  t.add("bonds_intact", static_cast<std::uint64_t>(w.bonds.intact_count()));
  t.add("contacts_touching", touching);
  t.add("sum_abs_contact_fn_N", sum_abs(w.contacts.fn));
  t.add("sum_abs_contact_fs_N", sum_abs(w.contacts.fs));
  t.add("sum_abs_bond_fn_N", sum_abs(w.bonds.fn));
  t.add("sum_abs_bond_fs_N", sum_abs(w.bonds.fs));
  t.add("sum_abs_bond_m_Nm", sum_abs(w.bonds.m));
  t.add("sum_abs_fx_N", sum_abs(w.particles.fx));
  t.add("max_abs_vx_m_s", max_abs(w.particles.vx));
  static const char* kWall[4] = {"left", "right", "bottom", "top"};
  for (std::size_t k = 0; k < 4; ++k) {
    t.add(std::string("wall_") + kWall[k] + "_pos_m", w.walls.pos[k]);
    t.add(std::string("wall_") + kWall[k] + "_force_N", w.walls.force[k]);
  }
  w.evaluate_energy();
  const fe::Energy& e = w.energy;
  t.add("energy_boundary_work_J", e.boundary_work);
  t.add("energy_fluid_work_J", e.fluid_work);
  t.add("energy_damping_J", e.damping);
  t.add("energy_friction_J", e.friction);
  t.add("energy_released_J", e.released);
  t.add("energy_strain_contacts_J", e.strain_contacts);
  t.add("energy_strain_bonds_J", e.strain_bonds);
  t.add("energy_kinetic_J", e.kinetic);
}

void add_fluid(Table& t, const fe::FluidNetwork& net) {
  t.add("fluid_domains", static_cast<std::uint64_t>(net.domain_count()));
  t.add("fluid_rebuilds", net.rebuilds);
  t.add("fluid_steps", net.fluid_steps);
  t.add_hash("fluid_pressure_hash", hash_of(net.pressure));
  t.add_hash("fluid_mass_hash", hash_of(net.mass));
  t.add_hash("fluid_aperture_hash", hash_of(net.pipe_aperture));
  t.add("fluid_max_pressure_Pa", max_abs(net.pressure));
  t.add("fluid_borehole_pressure_Pa",
        net.borehole >= 0 ? net.pressure[static_cast<std::size_t>(net.borehole)] : 0.0);
  t.add("fluid_injected_m3", net.injected);
  t.add("fluid_outflow_m3", net.outflow);
  t.add("fluid_total_mass_m3", net.total_mass());
  t.add("fluid_work_J", net.fluid_work);
}

// The table of a world after its run (and of its fluid, when coupled).
Table table_of(fe::World& w, const fe::FluidNetwork* net = nullptr) {
  Table t;
  add_world(t, w);
  if (net != nullptr) add_fluid(t, *net);
  return t;
}

// Every wall servo-controlled: sigma_x on left/right, sigma_y on bottom/top.
void servo_walls(fe::World& w, double sigma_x, double sigma_y) {
  for (std::size_t k = 0; k < 4; ++k) {
    w.walls.mode[k] = fe::WallMode::servo;
    w.walls.target[k] = k < 2 ? sigma_x : sigma_y;
  }
}

// A sealed network on the world's current graph, injected at `rate` into
// the borehole at the specimen's centre, coupled to the world.
void inject(fe::World& w, fe::FluidNetwork& net, double viscosity, double rate) {
  net.params.viscosity = viscosity;
  net.params.bulk_modulus = 2e9;
  net.params.rate = rate;
  net.params.borehole_x = net.params.borehole_y = 0.01;
  fe::build_fluid_network(w, 1e-15, net);
  w.fluid = &net;
  w.clear_topology_changed();  // build_fluid_network reads the graph as it is now
  w.compute_timestep();
}

const fe::CalibratedMaterial& lab() { return *fe::find_calibrated("lab", "fast"); }

// A bonded lab-material specimen, side 20 mm, smallest radius 0.5 mm.
fe::Specimen make_bonded_specimen(int threads) {
  fe::SpecimenSpec s;
  s.width = s.height = 0.02;
  s.radius_min = 0.5e-3;
  s.seed = 11;
  fe::GenesisOptions o;
  o.threads = threads;
  o.grain = 32;
  return fe::make_specimen(lab().micro, s, o);
}

const fe::Specimen& bonded_specimen() {
  static const fe::Specimen sp = make_bonded_specimen(1);
  return sp;
}

fe::WorldSettings settings(int threads) {
  fe::WorldSettings s;
  s.threads = threads;
  s.grain = 32;  // every parallel loop splits at two threads
  return s;
}

// ---- the scenes -------------------------------------------------------------

// Genesis: the specimen itself (its settling runs the step).
Table scene_genesis(int threads) {
  Table t;
  const fe::Specimen sp = make_bonded_specimen(threads);
  t.add("particles", static_cast<std::uint64_t>(sp.particle_count()));
  t.add_hash("specimen_bytes_hash", hash_of(fe::to_bytes(sp)));
  return t;
}

// Bond law and breakage: top and bottom walls pressed in fast, sides
// servo-held, until bonds break in tension and shear.
Table scene_bonds(int threads) {
  auto w = fe::make_world(bonded_specimen(), settings(threads));
  w->settings.damping = 0.05;
  for (std::size_t k : {std::size_t{fe::kBottom}, std::size_t{fe::kTop}}) {
    w->walls.mode[k] = fe::WallMode::velocity;
    w->walls.set_inward_velocity(k, 0.5);
  }
  w->walls.mode[fe::kLeft] = w->walls.mode[fe::kRight] = fe::WallMode::servo;
  w->walls.target[fe::kLeft] = w->walls.target[fe::kRight] = 1e6;
  w->run(2500);
  return table_of(*w);
}

// Contact law with friction: the same grains without bonds, sheared by
// the walls (top and bottom pressed in, sides moving out).
Table scene_contacts(int threads) {
  auto w = fe::make_world(bonded_specimen(), settings(threads));
  for (std::size_t k = 0; k < w->bonds.size(); ++k) {
    w->bonds.intact[k] = 0;
    w->bonds.fn[k] = w->bonds.fs[k] = w->bonds.m[k] = 0.0;
  }
  w->invalidate();
  w->settings.damping = 0.2;
  for (std::size_t k = 0; k < 4; ++k) {
    w->walls.mode[k] = fe::WallMode::velocity;
    w->walls.set_inward_velocity(k, k < 2 ? -0.2 : 0.3);
  }
  w->particles.vx[0] = 0.5;  // an impact among the grains
  w->run(2000);
  return table_of(*w);
}

// Walls: all four servo-controlled to unequal targets from rest.
Table scene_walls(int threads) {
  auto w = fe::make_world(bonded_specimen(), settings(threads));
  servo_walls(*w, 3e6, 1e6);
  w->run(2000);
  return table_of(*w);
}

// Fluid alone: grains fixed, a borehole injected at a constant rate into
// a sealed network of pressure-dependent apertures.
Table scene_fluid(int threads) {
  auto w = fe::make_world(bonded_specimen(), settings(threads));
  fe::cut_borehole(*w, 0.01, 0.01, 2e-3);
  for (auto& f : w->particles.fixed) f = 1;
  w->step();
  fe::FluidNetwork net;
  inject(*w, net, 1e-3, 1e-4);
  w->run(1500);
  return table_of(*w, &net);
}

// Coupled: servo-confined specimen with a borehole injected fast enough to
// break bonds and rebuild the network within the run.
Table scene_coupled(int threads) {
  auto w = fe::make_world(bonded_specimen(), settings(threads));
  fe::cut_borehole(*w, 0.01, 0.01, 2e-3);
  servo_walls(*w, 2e6, 1e6);
  w->run(1000);
  fe::FluidNetwork net;
  inject(*w, net, 0.01, 5e-3);
  w->settings.damping = 0.1;
  w->run(8000);
  return table_of(*w, &net);
}

// ---- storage ----------------------------------------------------------------

std::string golden_path(const std::string& scene) {
  return std::string(FRACMAP_GOLDEN_DIR) + "/" + scene + ".txt";
}

bool regenerating() {
  const char* v = std::getenv("FRACMAP_REGENERATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

void write_golden(const std::string& scene, const Table& t) {
  std::ofstream out(golden_path(scene));
  ASSERT_TRUE(out) << "cannot write " << golden_path(scene);
  out << "# Golden values of scene '" << scene << "' (tests/engine/test_golden.cpp).\n"
      << "# Doubles as %.17g and their bits; compared bit for bit at 1 and 2 threads.\n"
      << "# Regenerate only with a model version bump: FRACMAP_REGENERATE_GOLDEN=1.\n"
      << "model_version " << FRACMAP_MODEL_VERSION << "\n";
  for (const auto& [k, v] : t.rows) out << k << " " << v << "\n";
}

std::map<std::string, std::string> read_golden(const std::string& scene,
                                               std::vector<std::string>& order) {
  std::map<std::string, std::string> m;
  std::ifstream in(golden_path(scene));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    auto sp = line.find(' ');
    if (sp == std::string::npos) continue;
    order.push_back(line.substr(0, sp));
    m[line.substr(0, sp)] = line.substr(sp + 1);
  }
  return m;
}

void check_scene(const std::string& scene, Table (*run)(int)) {
  Table one = run(1);
  if (regenerating()) {
    write_golden(scene, one);
    GTEST_SKIP() << "regenerated " << golden_path(scene) << " (FRACMAP_REGENERATE_GOLDEN=1)";
  }
  std::vector<std::string> order;
  auto stored = read_golden(scene, order);
  ASSERT_FALSE(stored.empty()) << "no golden values at " << golden_path(scene)
                               << "; make them with FRACMAP_REGENERATE_GOLDEN=1";
  ASSERT_EQ(stored["model_version"], FRACMAP_MODEL_VERSION)
      << golden_path(scene) << " was made under another model version: regenerate it "
      << "(FRACMAP_REGENERATE_GOLDEN=1) as part of the version bump";
  Table two = run(2);
  for (const auto& [threads, table] : {std::pair{1, &one}, std::pair{2, &two}}) {
    std::map<std::string, std::string> now(table->rows.begin(), table->rows.end());
    for (const std::string& key : order) {
      if (key == "model_version") continue;
      EXPECT_TRUE(now.count(key)) << scene << ": stored quantity '" << key << "' is not produced";
    }
    for (const auto& [key, value] : table->rows) {
      auto it = stored.find(key);
      if (it == stored.end()) {
        ADD_FAILURE() << scene << ": '" << key << "' is not in " << golden_path(scene);
        continue;
      }
      EXPECT_EQ(value, it->second)
          << scene << " at " << threads << " thread(s): '" << key << "' moved from "
          << it->second << " to " << value
          << ". Physics changed: if on purpose, bump FRACMAP_MODEL_VERSION and regenerate "
          << "(FRACMAP_REGENERATE_GOLDEN=1, docs/decisions/0025-architecture.md).";
    }
  }
}

}  // namespace

TEST(Golden, Genesis) { check_scene("genesis", scene_genesis); }
TEST(Golden, BondLawAndBreakage) { check_scene("bonds", scene_bonds); }
TEST(Golden, ContactLawAndFriction) { check_scene("contacts", scene_contacts); }
TEST(Golden, ServoWalls) { check_scene("walls", scene_walls); }
TEST(Golden, FluidInjectionInFixedGrains) { check_scene("fluid", scene_fluid); }
TEST(Golden, CoupledInjectionWithBreakage) { check_scene("coupled", scene_coupled); }
