#pragma once
// Fluid network (Cundall's scheme, PHYSICS.md 2). Domains are the pores:
// the faces of the planar graph whose vertices are particle centres and
// whose edges join bonded, touching or just-opened pairs (fluid_graph.h).
// Pipes join the two domains an edge separates. A pipe whose pair is open
// (no intact bond, disks apart) has infinite conductance: the pores on its
// two sides keep their own geometry and join one pressure cluster.
//
// Fluid mass per domain is carried as its volume at zero pressure,
// m = V (1 + P/K_f) = base + excess, split so that flow and injection move
// only the small `excess` (round-off relative to what moved, not to the
// pore volume): mass is conserved to round-off through flow, mechanical
// volume change and network rebuilds, and P = K_f (m/V - 1) per cluster
// (clamped at 0 where the fluid cavitates, the default; fluid.cavitation =
// false keeps suction). The pressure
// update is the mass form of dP = (K_f/V)(sum Q dt - dV).
//
// Files: fluid_graph.cpp (graph and faces), fluid_network.cpp (build,
// rebuild and mass carry-over, geometry, permeability), fluid_clusters.cpp
// (apertures, clusters), fluid_flow.cpp (flow, injection, the fluid step),
// fluid_forces.cpp (pressure forces, the fluid's stiffness).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/fluid_coupling.h"
#include "engine/scene.h"

namespace fracmap::engine {

class World;

enum class DomainKind : std::uint8_t { interior = 0, borehole = 1 };

struct FluidParams {
  double viscosity = 0.135;         // Pa*s, mu
  double bulk_modulus = 10.0e9;     // Pa, K_f
  double residual_aperture = 0.0;   // m, w0 (set by build from the target permeability)
  double aperture_force = 0.0;      // N, F0 of w = w0 F0/(F + F0); 0: set by build
  bool drained = false;             // outer boundary at P = 0 (else sealed)
  bool cavitation = true;           // pressure clamped at 0 (false: suction is kept)
  InjectionMode mode = InjectionMode::rate;
  double rate = 0.0;                // m^3/s per metre of thickness into the borehole
  double pressure = 0.0;            // Pa, borehole pressure in pressure mode
  double volume_floor = 0.0;        // m^3, smallest domain volume (set by build)
  double min_radius = 0.0;          // m, smallest disk radius (set by build; radii stay)
  double borehole_x = 0.0, borehole_y = 0.0;  // m, centre of the borehole
  std::vector<PreFracture> bands;   // pre-fracture bands (beta on residual aperture)
  double band_origin_x = 0.0, band_origin_y = 0.0;  // m, borehole centre for L_d
  // The specimen's grading: w0 at a pipe is residual_aperture times the cube
  // root of the local scale r_min(x)/r_min, so the permeability does not
  // depend on the local grain size (docs/decisions/0036). Uniform: 1.
  Grading grading;
};

struct FluidNetwork {
  FluidParams params;
  // Domains (structure of arrays). Boundary vertices of domain d are
  // vertex[first[d] .. first[d+1]) in counter-clockwise order.
  std::vector<std::uint32_t> first;    // size domains + 1
  std::vector<std::uint32_t> vertex;   // particle ids
  std::vector<double> pressure;        // Pa, its cluster's pressure
  std::vector<double> base;            // m^3, share of the saturated pore fluid at build
  std::vector<double> mass;            // m^3, fluid added since build (excess); m = base + mass
  std::vector<double> volume;          // m^3, current pore volume (floored)
  std::vector<double> area;            // m^2, polygon area (grains included)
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
  std::vector<std::uint8_t> pipe_open;           // 1: pair open, infinite conductance
  // Pressure clusters (domains joined by open pipes), renewed every fluid
  // step: cluster of each domain; members of cluster c are
  // cluster_member[cluster_first[c] .. cluster_first[c+1]).
  std::vector<std::uint32_t> cluster_of;
  std::vector<std::uint32_t> cluster_first, cluster_member;
  std::vector<double> cluster_volume;            // m^3, sum of the members' V
  std::vector<double> cluster_base_minus_volume; // m^3, sum of (base - V)
  std::vector<double> cluster_mass;              // m^3, sum of excess (work array)
  std::vector<double> cluster_pressure;          // Pa
  std::vector<double> cluster_held;              // Pa, NaN where free
  std::vector<std::uint8_t> cluster_outer;       // 1: an open pipe reaches the outer boundary
  std::vector<std::uint32_t> cluster_fixed;      // clusters held or open to a drained boundary
  // Pipes that leave cluster c (finite, to another cluster or a drained
  // boundary): cluster_pipe[cluster_pipe_first[c] .. [c+1]), ascending.
  std::vector<std::uint32_t> cluster_pipe_first, cluster_pipe;
  bool open_edge_lost = false;  // a broken pair moved past kOpenEdgeGap: rebuild
  // The open pipes and holds update_clusters last grouped by; while they
  // stay the same only the clusters' sums are renewed.
  std::vector<std::uint8_t> grouped_open;
  std::vector<double> grouped_held;
  bool grouping_stale = true;    // pipes changed (build, rebuild)

  // Gather indices, made with the domains and pipes, so that the parallel
  // stages add in the order a serial loop over pipes or domain edges would
  // (the same bits at any thread count, and as the serial code had).
  // Pipes of domain d: domain_pipe[domain_pipe_first[d] .. [d+1]), ascending.
  std::vector<std::uint32_t> domain_pipe_first, domain_pipe;
  std::vector<std::uint32_t> outer_pipes;        // pipes with pipe_b -1, ascending
  // Edge ends at particle i: particle_end[particle_end_first[i] .. [i+1]),
  // ascending. End 2s is the start of edge s (vertex[s], to the next vertex
  // of its domain), end 2s+1 that edge's far end.
  std::vector<std::uint32_t> particle_end_first, particle_end;
  // Position of end c in particle_end, so that the domain passes write each
  // end's share where its particle's gather reads them one after another.
  std::vector<std::uint32_t> end_rank;
  std::vector<double> end_force;                 // N, (fx, fy) per position of particle_end (work array)
  std::vector<double> end_stiffness;             // N/m, per position of particle_end (work array)
  std::vector<double> pipe_flux;                 // m^3, mass moved from pipe_a to pipe_b (work array)

  // Bookkeeping, m^3 per metre at zero pressure.
  double injected = 0.0;        // into the borehole
  double outflow = 0.0;         // through a drained boundary
  double enclosed = 0.0;        // pores closed off from the outer region at rebuilds (at P = 0)
  double at_walls = 0.0;        // sealed: fluid of pores that joined the gap at the walls
  double initial_mass = 0.0;    // sum of base at build
  double fluid_work = 0.0;      // J, work of pressure forces on the particles
  std::uint64_t rebuilds = 0;
  std::uint64_t implicit_steps = 0, explicit_substeps = 0;
  std::uint64_t borehole_relocations = 0;  // rebuilds that found the borehole by its centre

  std::size_t domain_count() const { return pressure.size(); }
  std::size_t cluster_count() const { return cluster_volume.size(); }
  bool cluster_is_held(std::size_t c) const { return c < cluster_held.size() && !std::isnan(cluster_held[c]); }
  // Area the network covers, m^2: the sum of the domain polygons.
  double network_area() const;
  // Mechanical steps per fluid step. Stability does not depend on it (the
  // step is sub-cycled or implicit as needed); it trades the lag of the
  // pressure forces (held between fluid steps) for cost.
  std::uint32_t interval = 1;
  std::uint32_t since = 0;      // mechanical steps since the last fluid step
  std::uint64_t fluid_steps = 0;
  std::vector<double> scratch;  // per-cluster work array of fluid_step
  double total_mass() const;    // base + excess, m^3
  // (injected + enclosed - outflow) against the change of stored mass, relative.
  double mass_balance_error() const;
  // Macro permeability (1/(12 A)) sum w^3 dx^2 / L along x or y, m^2, dx
  // the pipe's span between its domains' centroids, A the network's area:
  // the affine estimate of a pipe network, which Darcy flow through it
  // matches (sum L w^3 cos^2 where L is the centroid distance).
  double network_permeability(const World& w, bool along_x) const;
  // The reference's formula k = (1/(12 A)) sum L w^3 over the pipes between
  // two domains, m^2, A the network's area (PHYSICS.md 2; no orientation
  // average: Darcy flow through an isotropic network gives about half).
  double formula_permeability() const;
};

// Builds the network on the world's current graph. The residual aperture
// follows from the target permeability k by the reference's formula:
// w0 = (12 k A / sum L)^(1/3), A the network's area, so that
// formula_permeability() of the unloaded apertures is k. On a graded
// specimen a pipe at local scale s has w0 s^(1/3) (k ~ w^3 / (12 spacing)),
// with w0 = (12 k A / sum L s)^(1/3). F0, where not
// given, is the mean compressive normal force F of the pairs the aperture
// law reads (contact plus bond compression), on the same definition.
void build_fluid_network(const World& w, double permeability, FluidNetwork& net);

// Rebuilds domains and pipes after a topology change, carrying fluid mass
// over exactly (joined domains take the volume-weighted pressure, split
// domains keep theirs). With a sealed boundary no fluid leaves: a pore
// that joined the outer region leaves its fluid in the gap at the walls
// (`at_walls`), which gives it back to pores closed off later.
void rebuild_fluid_network(const World& w, FluidNetwork& net);

// Stages of a fluid step (fluid_network.cpp, fluid_flow.cpp).
// Volumes (polygon minus disk sectors, floored), areas and centroids.
void update_geometry(const World& w, FluidNetwork& net);
// Apertures, pipe lengths and conductances from the pairs' state; marks
// open pipes.
void update_conductances(const World& w, FluidNetwork& net);
// L of pipe k (the cubic law's length): the distance between its domains'
// centroids, at most the path through the edge's midpoint with each half
// capped at the pair's centre distance, so pipes stay about one pore long
// next to a large domain (the borehole).
double pipe_length(const World& w, const FluidNetwork& net, std::size_t k);
// Mean compressive normal force F over the pipes whose pair is pressed
// (contact plus bond compression, as the aperture law reads it), N.
double mean_pipe_force(const World& w, const FluidNetwork& net);
// Pressure clusters from the open pipes; sums of volume per cluster. The
// grouping is redone only when the open pipes or the holds changed.
void update_clusters(FluidNetwork& net, int threads, std::size_t grain);
// Pressure forces of every domain on its boundary particles, into
// particles.ext_fx/ext_fy.
void pressure_forces(World& w, FluidNetwork& net);
// The fluid's contribution to the critical time step (add_fluid_stiffness)
// and the fluid step: fluid_coupling.h, the world's only door to the fluid.

}  // namespace fracmap::engine
