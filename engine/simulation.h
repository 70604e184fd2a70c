#pragma once
// One simulation of a scene: specimen -> world, borehole cut-out,
// pre-fracture bands, servo confinement to (sigma_H, sigma_h), then the
// injection phase when the scene injects. Pure computation: the caller
// supplies the specimen (cached by studies/) and receives every result.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/bonds.h"
#include "engine/classify.h"
#include "engine/genesis.h"
#include "engine/health.h"
#include "engine/profile.h"
#include "engine/scene.h"
#include "engine/seismic.h"

namespace fracmap::engine {

struct SimulationControl {
  // Polled every `poll_every` steps; returning true stops the run cleanly
  // with status `interrupted`.
  std::function<bool()> should_stop;
  // Called with the fraction done (0..1) at the same cadence.
  std::function<void(double)> progress;
  std::uint64_t poll_every = 500;
  // All steps, confinement included, before the run ends with status
  // step_budget_exceeded (checked every poll); 0: no budget.
  std::uint64_t max_steps = kDefaultStepBudget;
};

// One row of the time series (SI units; energies in J per metre of thickness).
struct TimeSample {
  double time = 0.0;               // s since injection start (or since loading)
  double injection_pressure = 0.0; // Pa, borehole pressure
  double injected_volume = 0.0;    // m^3 per metre of thickness
  std::uint32_t cracks_tensile = 0, cracks_shear = 0;
  std::uint32_t events = 0;
  double kinetic = 0.0, strain = 0.0, damping = 0.0, friction = 0.0;
  double boundary_work = 0.0, fluid_work = 0.0, released = 0.0;
};

// Particle state at one time, for figures and VTK export.
struct Snapshot {
  double time = 0.0;                      // s of injected time
  std::vector<double> x, y, radius;       // m
  std::vector<double> vx, vy;             // m/s
  std::vector<double> pressure;           // Pa, fluid pressure next to each particle (0 without fluid)
  std::vector<std::uint8_t> in_band;      // 1 if the particle belongs to a pre-fracture band
  std::size_t cracks = 0;                 // cracks recorded up to this time
};

struct SimulationResult {
  RunStatus status = RunStatus::ok;
  std::string reason;                     // one line when status != ok
  std::uint64_t failed_step = 0;
  std::size_t particles = 0;
  std::size_t bonds = 0;
  std::uint64_t steps = 0;                // all steps, confinement included
  double simulated_time = 0.0;            // s, all phases (not time-scaled)
  double time_scale = 1.0;                // -, Numerics::time_scale the run used
  double confinement_time = 0.0;          // s, spent reaching (sigma_H, sigma_h)
  double wall_s = 0.0;                    // s of wall clock
  double dt = 0.0;                        // s, step at the end
  // Fluid figures (zero without injection).
  double breakdown_pressure = 0.0;        // Pa, peak borehole pressure before the first drop
  double max_pressure = 0.0;              // Pa
  double injected_volume = 0.0;           // m^3 per metre
  double mass_balance_error = 0.0;        // -, relative
  std::uint64_t fluid_rebuilds = 0;       // network rebuilds (topology changes)
  std::uint64_t fluid_implicit_steps = 0; // fluid steps solved implicitly
  std::uint64_t fluid_explicit_steps = 0; // explicit (sub)steps
  // The fluid's accounting (docs/decisions/0015), m^3 per metre.
  double fluid_at_walls = 0.0;            // sealed: fluid of pores that joined the gap at the walls
  double fluid_enclosed = 0.0;            // pores closed off from outside at rebuilds (at P = 0)
  std::uint64_t borehole_relocations = 0; // rebuilds that found the borehole by its centre
  bool cavitation = false;                // pressure was clamped at 0 (fluid.cavitation)
  double energy_balance_error = 0.0;      // -, relative
  std::vector<Crack> cracks;              // every break, time-ordered; times after
                                          // injection_start in injected time
  std::vector<TimeSample> timeseries;
  std::vector<Snapshot> snapshots;
  std::array<double, static_cast<std::size_t>(Stage::count)> stage_seconds{};
  std::vector<std::uint8_t> particle_in_band;  // final particles, 1 in a band
  std::vector<SeismicEvent> events;       // induced seismicity of the injection phase
  std::vector<PrefractureOutcome> outcomes;  // one per pre-fracture
  std::vector<PressureSample> final_pressure;  // pores at the end (empty without fluid)
  // Pores when the injection began (the network as built on the confined
  // specimen; empty without fluid): with final_pressure, the fluid a region
  // gained (engine/field_metrics.h).
  std::vector<PressureSample> initial_pressure;
  // The pores' polygons of initial_pressure and final_pressure (the fault's
  // leakage by area, decision 0042; empty without fluid).
  PorePolygons initial_shapes, final_shapes;
  double final_pressure_time = 0.0;       // s since injection start, of final_pressure
  // Per pre-fracture, its band at every time-series sample (the last at
  // the end), bins of the scene's thresholds: what classify() reads.
  std::vector<std::vector<BandSample>> band_trace;
  // s since injection start when injection.until = "decided" stopped the
  // run (every pre-fracture settled); none: it ran to its duration.
  std::optional<double> decided_at;
  double particle_diameter = 0.0;         // m, mean, the length unit of the classification
  double injection_start = 0.0;           // s, simulated time when injection began
};

// Classifies a run from its fields with the scene's thresholds
// (scene.analysis.classify); a stored run with other thresholds, without
// re-simulating.
std::vector<PrefractureOutcome> classify_run(const Scene& scene, const SimulationResult& r,
                                             double borehole_x, double borehole_y);

// Marks the bonds whose contact point lies inside a pre-fracture band and
// scales their strengths by alpha. Returns the number marked.
std::size_t mark_prefracture_bonds(World& w, const Scene& scene, double cx, double cy);

// Gives each pre-fracture with smooth_joint its centre line as a smooth
// joint (joints.h, decision 0043); a joint_cohesionless one loses its own
// pairs' bonds first (no crack: before any load).
void install_smooth_joints(World& w, const Scene& scene, double cx, double cy);

// Runs the scene on the specimen. Never throws for numerical trouble: the
// result's status names it.
SimulationResult simulate(const Scene& scene, const Specimen& specimen,
                          const SimulationControl& control = {});

}  // namespace fracmap::engine
