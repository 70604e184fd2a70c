// The critical time step: sqrt(m/k) over the particles, k the stiffness
// of their contacts, bonds and walls (renewed at each rebuild) plus that of
// the pore fluid (the fluid's own function, renewed every fluid step).
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/fluid_coupling.h"
#include "engine/world.h"

namespace fracmap::engine {

void World::compute_timestep() {
  const Particles& p = particles;
  std::size_t n = p.size();
  const double t = settings.thickness;
  const double ec = material.contact_modulus;
  const double kap = material.stiffness_ratio;
  const double kap_b = material.bond_stiffness_ratio;
  const double shear_factor = std::max(1.0, 1.0 / kap);
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  // Contacts that touch or could touch before the next rebuild.
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    std::uint32_t i = contacts.a[k], j = contacts.b[k];
    double ri = p.radius[i], rj = p.radius[j];
    double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    double gap = std::sqrt(dx * dx + dy * dy) - ri - rj;
    if (gap > 0.5 * skin_) continue;
    double kn = contacts.kn[k];
    double ks = kn / kap;
    kt[i] += kn * shear_factor;
    kt[j] += kn * shear_factor;
    kr[i] += ks * ri * ri;
    kr[j] += ks * rj * rj;
  }
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    if (!bonds.intact[k]) continue;
    std::uint32_t i = bonds.a[k], j = bonds.b[k];
    double area = 2.0 * bonds.radius[k] * t;
    double inert = (2.0 / 3.0) * t * bonds.radius[k] * bonds.radius[k] * bonds.radius[k];
    double kn = bonds.kn[k] * area;
    double ks = bonds.ks[k] * area;
    kt[i] += kn * std::max(1.0, 1.0 / kap_b);
    kt[j] += kn * std::max(1.0, 1.0 / kap_b);
    kr[i] += ks * p.radius[i] * p.radius[i] + bonds.kn[k] * inert;
    kr[j] += ks * p.radius[j] * p.radius[j] + bonds.kn[k] * inert;
  }
  for (std::size_t e = 0; e < walls.near_particle.size(); ++e) {
    kt[walls.near_particle[e]] += walls.stiffness;
  }
  double rot = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    // Margin: one more contact may form before the next rebuild.
    kt[i] += ec * t * shear_factor;
    double krot = kr[i] + ec * t / kap * p.radius[i] * p.radius[i];
    rot = std::min(rot, std::sqrt(p.inertia[i] / krot));
  }
  stiffness_mech_ = std::move(kt);
  rotation_critical_ = rot;
  update_fluid_timestep();
}

void World::update_fluid_timestep() {
  const Particles& p = particles;
  std::size_t n = p.size();
  if (stiffness_mech_.size() != n) return;  // before the first neighbour build
  std::vector<double>& kt = stiffness_scratch_;  // reused: this runs every fluid step
  kt = stiffness_mech_;
  // Pore fluid is a spring too (fluid.h); pores shrink and stiffen between
  // rebuilds, so this part is renewed at every fluid step.
  if (fluid) add_fluid_stiffness(*fluid, particles, settings.thickness, settings.threads, settings.grain, kt);
  // The square root is monotonic and correctly rounded, so the root of the
  // smallest m/k is the smallest root: one instead of one per particle.
  double ratio = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) ratio = std::min(ratio, p.mass[i] / kt[i]);
  critical_dt = std::min(rotation_critical_, std::sqrt(ratio));
  if (settings.fixed_timestep > 0.0) {
    dt = settings.fixed_timestep;
    if (dt > critical_dt) {
      health.timestep_violations += 1;
      health.fail(RunStatus::timestep_above_critical, steps, dt / critical_dt);
    }
  } else {
    dt = settings.timestep_safety * critical_dt;
  }
}

}  // namespace fracmap::engine
