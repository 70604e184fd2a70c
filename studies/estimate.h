#pragma once
// What a run will cost before it starts (docs/decisions/0027): steps from
// the scene (a confinement allowance plus the injected time over the time
// step estimate, DESIGN.md), particle-steps = particles x steps, and wall
// time at a rate measured on this build (the `done` runs of a database) or,
// where nothing was measured, a stated constant. The budget (`--max-wall`)
// is checked against the estimate before anything runs.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scene.h"

namespace fracmap::db {
struct MeasuredCost;
}

namespace fracmap::study {

// Seconds per particle-step before anything was measured: 1.5e6
// particle-steps per second, one run at 1 thread, as measured on the 2-core
// VM with the lab scene at draft (the tiny scene runs 3.1e6/s; DESIGN.md's
// 1e7 per core is not reached by the coupled scenes there). The slower
// figure, so that a first estimate errs long.
inline constexpr double kDefaultSecondsPerParticleStep = 1.0 / 1.5e6;
// `--max-wall` when not given: 7 days, far above any shipped study (the
// paper-level Zhou matrix with 3 seeds is about 62 h on 2 threads), so it
// stops only what no one meant (injection.duration_s = 1e9).
inline constexpr double kDefaultMaxWallS = 7.0 * 24.0 * 3600.0;

// Steps of one run: the confinement allowance plus the injection's; an upper
// bound where the injection ends when decided (`until = "decided"`).
double estimated_steps(const engine::Scene& scene);
// particles x estimated_steps: the run's cost for ordering and the ETA.
double estimated_particle_steps(const engine::Scene& scene);

// Seconds per particle-step, measured over `costs` (runs at `threads`
// preferred, any thread count otherwise), else kDefaultSecondsPerParticleStep.
// Where `estimated` (run id -> its estimated particle-steps) covers some of
// them, those runs alone give the rate per *estimated* particle-step: a
// study's done runs then correct the step estimate of its other points
// (same scene but for the axes), not only the speed of this machine.
struct Rate {
  double seconds_per_particle_step = kDefaultSecondsPerParticleStep;
  std::size_t measured_runs = 0;  // 0: the constant
  bool same_threads = false;      // measured at the thread count asked for
  bool per_estimate = false;      // from `estimated` runs (the study's own)
};
Rate particle_step_rate(const std::vector<db::MeasuredCost>& costs, int threads,
                        const std::map<std::string, double>& estimated = {});

// The estimate of one invocation: its runs' particle-steps, the longest run,
// and the wall time of J lanes taking the runs longest first.
struct WallEstimate {
  std::size_t runs = 0;
  double particle_steps = 0.0;   // all runs
  double largest_particles = 0.0, largest_steps = 0.0;  // the costliest run
  double wall_s = 0.0;
  Rate rate;
};
WallEstimate estimate_wall(const std::vector<const engine::Scene*>& scenes, const Rate& rate,
                           int lanes);

// One line for the user: "3 run(s), 2.1e+07 particle-steps (largest ...), about 4s ...".
std::string describe(const WallEstimate& e, int jobs, int threads);

// `--max-wall`: "HH:MM:SS", "D-HH:MM:SS" (as sbatch --time), or seconds;
// "0": no budget (nullopt). Throws std::invalid_argument naming what is valid.
std::optional<double> parse_wall_budget(std::string_view text);

// "01:02:03" (or "3-01:02:03" past a day), for messages.
std::string wall_text(double seconds);

}  // namespace fracmap::study
