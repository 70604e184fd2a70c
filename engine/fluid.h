#pragma once
// Fluid network (Cundall's scheme, PHYSICS.md 2). Domains are the faces of
// the planar graph whose vertices are particle centres and whose edges join
// bonded or touching pairs; pipes join the two domains an edge separates.
// Fluid mass per domain is carried as its volume at zero pressure,
// m = V (1 + P/K_f) = base + excess, split so that flow and injection move
// only the small `excess` (round-off relative to what moved, not to the
// pore volume): mass is conserved to round-off through flow, mechanical
// volume change and network rebuilds, and P = max(0, K_f (m/V - 1)) (a
// domain whose pores grow faster than fluid arrives cavitates at P = 0).
// The pressure update is the mass form of dP = (K_f/V)(sum Q dt - dV).
#include <cstdint>
#include <vector>

#include "engine/scene.h"

namespace fracmap::engine {

class World;

enum class DomainKind : std::uint8_t { interior = 0, borehole = 1 };

struct FluidParams {
  double viscosity = 0.135;         // Pa*s, mu
  double bulk_modulus = 10.0e9;     // Pa, K_f
  double residual_aperture = 0.0;   // m, w0 (set by build from the target permeability)
  double aperture_force = 0.0;      // N, F0 of w = w0 F0/(F + F0)
  bool drained = false;             // outer boundary at P = 0 (else sealed)
  InjectionMode mode = InjectionMode::rate;
  double rate = 0.0;                // m^3/s per metre of thickness into the borehole
  double pressure = 0.0;            // Pa, borehole pressure in pressure mode
  double volume_floor = 0.0;        // m^3, smallest domain volume (set by build)
  double borehole_x = 0.0, borehole_y = 0.0;  // m, centre of the borehole
  std::vector<PreFracture> bands;   // pre-fracture bands (beta on residual aperture)
  double band_origin_x = 0.0, band_origin_y = 0.0;  // m, borehole centre for L_d
};

struct FluidNetwork {
  FluidParams params;
  // Domains (structure of arrays). Boundary vertices of domain d are
  // vertex[first[d] .. first[d+1]) in counter-clockwise order.
  std::vector<std::uint32_t> first;    // size domains + 1
  std::vector<std::uint32_t> vertex;   // particle ids
  std::vector<double> pressure;        // Pa
  std::vector<double> base;            // m^3, share of the saturated pore fluid at build
  std::vector<double> mass;            // m^3, fluid added since build (excess); m = base + mass
  std::vector<double> volume;          // m^3, current pore volume (floored)
  std::vector<double> cx, cy;          // m, polygon centroid
  std::vector<DomainKind> kind;
  // Held pressure per domain (Pa), NaN where free: boundary conditions of
  // permeameter tests. Mass needed to hold it counts as injected.
  std::vector<double> held;
  std::int64_t borehole = -1;          // domain of the borehole, -1 if none
  // Pipes: one per graph edge separating two domains; `outer` pipes lead
  // to the outer boundary (domain_b = -1 there).
  std::vector<std::uint32_t> pipe_p, pipe_q;     // the edge's particles
  std::vector<std::int64_t> pipe_a, pipe_b;      // domains (pipe_b -1: outer boundary)
  std::vector<double> pipe_w0;                   // m, residual aperture (beta applied)
  std::vector<std::int64_t> pipe_bond;           // bond of the edge's pair, -1 if none
  std::vector<double> pipe_conductance;          // m^3/(Pa s), w^3/(12 mu L), this step
  std::vector<double> pipe_length;               // m, L of the cubic law, this step
  std::vector<double> pipe_aperture;             // m, w, this step

  // Bookkeeping, m^3 per metre at zero pressure.
  double injected = 0.0;        // into the borehole
  double outflow = 0.0;         // through a drained boundary
  double initial_mass = 0.0;    // sum of base at build
  double fluid_work = 0.0;      // J, work of pressure forces on the particles
  std::uint64_t rebuilds = 0;
  std::uint64_t implicit_steps = 0, explicit_substeps = 0;

  std::vector<double> area;            // m^2, polygon area (grains included)

  std::size_t domain_count() const { return pressure.size(); }
  // Area the network covers, m^2: the sum of the domain polygons.
  double network_area() const;
  // Mechanical steps per fluid step. Stability does not depend on it (the
  // step is sub-cycled or implicit as needed); it trades the lag of the
  // pressure forces (held between fluid steps) for cost.
  std::uint32_t interval = 1;
  std::uint32_t since = 0;      // mechanical steps since the last fluid step
  std::uint64_t fluid_steps = 0;
  std::vector<double> scratch;  // per-domain work array of fluid_step
  double total_mass() const;    // base + excess, m^3
  // (injected - outflow) against the change of stored mass, relative.
  double mass_balance_error() const;
  // Macro permeability (1/(12 A)) sum L w^3 cos^2 along x or y, m^2, with
  // A the network's own area (the affine estimate of a pipe network).
  double network_permeability(const World& w, bool along_x) const;
  // The reference's formula k = (1/(12 A)) sum L w^3 over the pipes between
  // two domains, m^2, A the network's area (PHYSICS.md 2; no orientation
  // average: Darcy flow through an isotropic network gives about half).
  double formula_permeability() const;
};

// Builds the network on the world's current graph. The residual aperture
// follows from the target permeability k: w0 = (24 k A / sum L)^(1/3), A
// the network's area; 24 = 12 x 2 is the isotropic 2D projection of the
// pipe directions (PHYSICS.md writes 12: that is the 1D form, twice the
// permeability of an isotropic 2D network of the same pipes).
void build_fluid_network(const World& w, double permeability, FluidNetwork& net);

// Rebuilds domains and pipes after a topology change, carrying fluid mass
// over exactly (joined domains take the volume-weighted pressure, split
// domains keep theirs).
void rebuild_fluid_network(const World& w, FluidNetwork& net);

// One fluid step of length dt: apertures, flow (explicit, sub-cycled or
// implicit as stability requires), injection, pressure from mass and the
// mechanical volume, and pressure forces into particles.ext_fx/ext_fy.
// Returns false when pressure became non-finite.
bool fluid_step(World& w, FluidNetwork& net, double dt);

}  // namespace fracmap::engine
