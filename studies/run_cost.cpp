#include "studies/run_cost.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/genesis.h"

namespace fracmap::study {

namespace {

// Steps allowed for reaching the confinement before injection: a guess for
// the estimate only (the engine stops when the walls are at their targets).
constexpr double kConfinementSteps = 2.0e4;

}  // namespace

double seconds_per_particle_step(const std::vector<db::MeasuredCost>& costs, int threads,
                                 bool& measured) {
  // Prefer runs measured at this thread count; any thread count otherwise.
  for (int pass = 0; pass < 2; ++pass) {
    double wall = 0.0, work = 0.0;
    for (const db::MeasuredCost& c : costs) {
      if (pass == 0 && c.threads != threads) continue;
      wall += c.wall_s;
      work += static_cast<double>(c.particles) * static_cast<double>(c.steps);
    }
    if (work > 0.0 && wall > 0.0) {
      measured = true;
      return wall / work;
    }
  }
  measured = false;
  return kDefaultSecondsPerParticleStep;
}

double estimated_particle_steps(const engine::Scene& scene) {
  const double n = static_cast<double>(engine::expected_particle_count(scene.specimen));
  double steps = kConfinementSteps;
  if (scene.inject && scene.injection.duration > 0.0) {
    double dt = scene.numerics.fixed_timestep;
    if (dt <= 0.0) {
      // DESIGN.md: dt ~ safety*sqrt(m/k_sum), m ~ rho*pi*r^2*t*s, k_sum ~ 4*E_c*t.
      const double r = scene.specimen.radius_min;
      const double m = scene.material.density * std::numbers::pi * r * r *
                       std::max(scene.numerics.mass_scaling, 1.0);
      const double k = 4.0 * scene.material.contact_modulus;
      dt = scene.numerics.timestep_safety * std::sqrt(m / k);
    }
    const double scale = std::max(scene.numerics.time_scale, 1.0);
    if (dt > 0.0 && std::isfinite(dt)) steps += scene.injection.duration / (scale * dt);
  }
  return n * steps;
}

}  // namespace fracmap::study
