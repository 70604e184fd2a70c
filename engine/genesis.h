#pragma once
// Specimen genesis (PHYSICS.md 1, after Potyondy & Cundall 2004): seeded and
// deterministic. Disks are placed at reduced radii without overlap, expanded
// to the target porosity with zero friction, consolidated by servo walls to
// a small isotropic stress, floaters are eliminated and parallel bonds are
// installed. The result depends only on (material, spec).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/scene.h"
#include "engine/world.h"

namespace fracmap::engine {

// Bumped when genesis changes what it produces for the same inputs: it is
// part of a specimen's bytes and of its cache key (specimen_bytes.cpp).
inline constexpr std::uint32_t kGenesisVersion = 3;

// A consolidated, bonded specimen: geometry and bond strengths.
struct Specimen {
  Material material;
  SpecimenSpec spec;
  std::vector<double> x, y, radius;             // m
  std::vector<std::uint32_t> bond_a, bond_b;    // particle indices, a < b, sorted
  std::vector<double> bond_tensile, bond_shear; // Pa, strength of each bond
  std::array<double, 4> walls{};                // m, left, right, bottom, top
  // Genesis figures, for reports.
  double porosity = 0.0;           // -, final 2D porosity inside the walls
  double mean_coordination = 0.0;  // -, contacts per particle after consolidation
  std::uint64_t genesis_steps = 0; // cycles used
  std::uint32_t floaters_removed = 0;

  std::size_t particle_count() const { return x.size(); }
};

struct GenesisOptions {
  int threads = 1;
  std::size_t grain = 512;             // items per parallel task
  double equilibrium_ratio = 1e-3;     // -, unbalanced force ratio counted as equilibrium
  double stress_tolerance = 0.02;      // -, relative servo tolerance
  std::uint64_t max_steps = 400000;    // cycles budget for the whole genesis
};

// Number of particles genesis will create for spec (before floater removal).
std::size_t expected_particle_count(const SpecimenSpec& spec);

// Builds a consolidated specimen. Deterministic in (material, spec).
Specimen make_specimen(const Material& material, const SpecimenSpec& spec,
                       const GenesisOptions& options = {});

// The same geometry and bond network with another material: stiffnesses
// follow the new moduli, each bond keeps its standard score in the new
// strength distributions. Used by calibration to search on one packing.
Specimen with_material(const Specimen& specimen, const Material& material);

// The same specimen with disk i renumbered new_index[i] (a permutation of
// 0..n-1); bonds keep their strengths and stay sorted by (a, b).
Specimen renumbered(const Specimen& specimen, std::span<const std::uint32_t> new_index);

// The same specimen renumbered along a Z-order curve of grain-sized cells:
// neighbours get nearby indices, so the pair loops touch nearby memory.
// Each bond keeps its strengths; the physics is the same, the summation
// order (and so the last bits) is not.
Specimen spatially_ordered(const Specimen& specimen);

// A world holding the specimen at rest, walls fixed at the specimen's box.
std::unique_ptr<World> make_world(const Specimen& specimen, const WorldSettings& settings);

// Borehole cut-out: removes the particles whose centres lie within `radius`
// of (cx, cy), with their bonds; the caller re-equilibrates. Returns the
// number removed.
std::size_t cut_borehole(World& w, double cx, double cy, double radius);

// Cycles until the unbalanced force ratio is below `ratio` and every servo
// wall is within `stress_tol` of its target (checked every `every` steps),
// or `max_steps` pass. `keep_going`, when set, is asked after every chunk
// (with the steps taken so far) and stops the loop by returning false.
// Returns the steps taken.
std::uint64_t run_to_equilibrium(World& w, double ratio, double stress_tol,
                                 std::uint64_t max_steps, std::uint64_t every = 100,
                                 const std::function<bool(std::uint64_t)>& keep_going = {});

// Bytes of a specimen (little-endian, versioned) and back. The same
// specimen gives the same bytes. `from_bytes` returns false on bad input.
std::vector<std::uint8_t> to_bytes(const Specimen& s);
bool from_bytes(const std::vector<std::uint8_t>& bytes, Specimen& out, std::string& error);

// Hash of the inputs that determine a specimen (cache key), hex text.
std::string specimen_key(const Material& material, const SpecimenSpec& spec);

}  // namespace fracmap::engine
