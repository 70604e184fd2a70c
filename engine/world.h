#pragma once
// World: the mutable state of one simulation (particles, contacts, bonds,
// walls, cracks, energy, health) and the step that advances it. The step
// reads as its stages (world.cpp); each is a member function that times
// itself, defined in its concept's file: contacts.cpp, bonds.cpp,
// walls.cpp, integrate.cpp, timestep.cpp, energy.cpp (docs/architecture.md).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/bonds.h"
#include "engine/contacts.h"
#include "engine/energy.h"
#include "engine/health.h"
#include "engine/joints.h"
#include "engine/particles.h"
#include "engine/profile.h"
#include "engine/scene.h"
#include "engine/walls.h"


namespace fracmap::engine {

struct WorldSettings {
  double thickness = 1.0;        // m, out-of-plane t
  double damping = 0.7;          // -, local damping coefficient a
  double timestep_safety = 0.8;  // -, dt = safety*critical
  double fixed_timestep = 0.0;   // s, > 0 forces dt; the run stops if above critical
  double mass_scaling = 1.0;     // -, factor on m and I (recorded by callers)
  double skin_ratio = 0.3;       // -, Verlet skin = ratio*r_min
  double overlap_limit = 0.5;    // -, overlap/min radius that stops the run
  int threads = 1;               // intra-run threads; results do not depend on it
  std::size_t grain = 512;       // items per parallel task (tests lower it to exercise threads)
  bool track_energy = true;      // accumulate damping/friction/boundary work
};

class World {
 public:
  World(const Material& material, const WorldSettings& settings);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  Material material;
  WorldSettings settings;
  Particles particles;
  Contacts contacts;
  Bonds bonds;
  Walls walls;
  std::vector<Crack> cracks;
  Energy energy;
  Health health;
  Profile profile;

  double time = 0.0;            // s, simulated time
  std::uint64_t steps = 0;      // steps taken
  double dt = 0.0;              // s, current step
  double critical_dt = 0.0;     // s, min sqrt(m/k) over particles (no safety factor)
  std::uint64_t rebuilds = 0;   // neighbour list rebuilds
  // Fluid network coupled to this world (owned by the caller); null: none.
  // The world reaches it only through fluid_coupling.h.
  struct FluidNetwork* fluid = nullptr;

  // The pore graph changed since the last clear: a contact formed or
  // opened between disks that never had a bond (a broken bond keeps its
  // edge while the gap is small: fluid_graph.h). The fluid network
  // rebuilds on it.
  bool topology_changed() const { return topology_changed_; }
  void clear_topology_changed() { topology_changed_ = false; }

  // Advances one step; does nothing once health has failed.
  void step();
  // Up to n steps; stops early on failure. Returns the steps taken.
  std::uint64_t run(std::uint64_t n);

  // After radii, masses or positions were changed from outside.
  void invalidate() { needs_rebuild_ = true; }
  // Sets masses and inertias from the radii and the material density.
  void update_masses();
  // Wall contact stiffness and servo bound from the material and radii.
  void configure_walls();
  // Makes the walls with which[w] != 0 absorbing (walls.h), the others not;
  // their impedances from the packing as it is now (estimate_wave_speeds).
  void set_absorbing_walls(const std::array<std::uint8_t, 4>& which);
  // Adds an intact bond between a < b with the given strengths (zero force).
  void add_bond(std::uint32_t a, std::uint32_t b, double tensile_strength, double shear_strength);
  // Gives the pairs that straddle these lines the smooth-joint contact
  // (joints.h) from the next neighbour rebuild on; their forces carry over.
  void set_joints(std::vector<Joint> joints);
  const std::vector<Joint>& joints() const { return joints_; }
  // Removes particles with keep[i] == 0 together with their bonds and contacts.
  void remove_particles(const std::vector<std::uint8_t>& keep);

  // Mean |resultant force| over mean |contact force| (0 when nothing touches).
  double unbalanced_force_ratio();
  // Evaluates the state terms of the energy (strain, kinetic).
  void evaluate_energy();
  // Evaluates the energy balance; counts a warning above `warn` and stops
  // the run (energy_drift) above `fail`. Returns the relative error.
  double check_energy_balance(double warn, double fail);
  // Zeroes the path terms and takes the current stored energy as initial.
  void reset_energy();
  // Number of touching contacts of each particle (rebuilds the list if stale).
  std::vector<int> coordination();
  // Recomputes the critical and current step (also done at every
  // neighbour rebuild); includes the stiffness of pore fluid when coupled.
  void compute_timestep();
  // Renews the pore-fluid part of the critical step (cheap; every fluid step).
  void update_fluid_timestep();
  // Sets every velocity to zero.
  void freeze();
  // Smallest radius in the world, m.
  double min_radius() const;
  double max_radius() const;
  // FNV-1a hash of the full state, for determinism tests.
  std::uint64_t state_hash() const;

 private:
  struct Arena;  // the TBB arena of settings.threads (world.cpp)

  void refresh_neighbors();
  void find_near_walls();
  void update_contacts(std::vector<std::uint32_t>& old_a, std::vector<std::uint32_t>& old_b,
                       std::vector<double>& old_fs, std::vector<std::uint8_t>& old_touching,
                       std::vector<std::int8_t>& old_joint, std::vector<double>& old_un);
  void start_joint_pairs(const std::vector<std::int8_t>& old_joint);
  void contact_forces();
  void bond_forces();
  void break_bonds();
  void wall_forces();
  void fluid_step();
  void build_gather_list();
  void gather_forces();
  void integrate();
  void move_walls();

  bool needs_rebuild_ = true;
  bool topology_changed_ = false;
  std::vector<double> stiffness_mech_;   // N/m per particle, contacts+bonds+walls+margin
  std::vector<double> stiffness_scratch_;// N/m per particle, with pore fluid
  std::vector<std::uint32_t> bonds_outside_pairs_;  // bonds whose pair is not in the pair list
  std::vector<Joint> joints_;            // smooth joints (joints.h); empty: none
  // Gather list (CSR, rebuilt with the pair list): particle i's slots are
  // gather_slot_[gather_first_[i] .. gather_first_[i+1]), each a slot index
  // shifted left by 2 with the flags below.
  static constexpr std::uint32_t kGatherOnB = 1;   // the particle is the pair's b
  static constexpr std::uint32_t kGatherBond = 2;  // a bond slot, not a contact
  std::vector<std::uint32_t> gather_first_, gather_slot_;
  bool bonds_at_strength_ = false;       // some bond reached its strength this step
  double rotation_critical_ = 0.0;       // s, rotational critical step
  double skin_ = 0.0;
  double kinetic_now_ = 0.0;
  std::unique_ptr<Arena> arena_;
};

}  // namespace fracmap::engine
