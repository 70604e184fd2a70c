#pragma once
// What a run costs, before it runs: particle-steps from the scene, and
// seconds per particle-step from the runs the database has measured. The
// runner orders its jobs longest first and reports an ETA with them.
#include <vector>

#include "db/run_queries.h"
#include "engine/scene.h"

namespace fracmap::study {

// Seconds per particle-step before anything was measured (DESIGN.md: about
// 1e7 particle-steps per second per core).
inline constexpr double kDefaultSecondsPerParticleStep = 1.0e-7;

// Estimated cost of a scene in particle-steps (particles x steps), for the
// order of the runs and, scaled by measured seconds per particle-step, the ETA.
double estimated_particle_steps(const engine::Scene& scene);

// Seconds per particle-step measured by `costs`, preferring runs at
// `threads`; the default (measured = false) when nothing was measured.
double seconds_per_particle_step(const std::vector<db::MeasuredCost>& costs, int threads,
                                 bool& measured);

}  // namespace fracmap::study
