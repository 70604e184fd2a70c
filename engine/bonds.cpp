#include "engine/bonds.h"

#include "engine/neighbors.h"

namespace fracmap::engine {

std::size_t Bonds::intact_count() const {
  std::size_t n = 0;
  for (std::uint8_t v : intact) n += v;
  return n;
}

void Bonds::resize(std::size_t n) {
  for (auto* v : {&a, &b}) v->resize(n, 0);
  for (auto* v : {&radius, &kn, &ks, &tensile_strength, &shear_strength, &fn, &fs, &m,
                  &stiff_n, &stiff_s, &stiff_m, &area, &inertia, &inv_area, &r_over_inertia}) {
    v->resize(n, 0.0);
  }
  load.resize(n);
  intact.resize(n, 0);
  at_strength.resize(n, 0);
  in_band.resize(n, 0);
}

void Bonds::update_constants(std::size_t k, double thickness) {
  double r = radius[k];
  area[k] = 2.0 * r * thickness;
  inertia[k] = (2.0 / 3.0) * thickness * r * r * r;
  stiff_n[k] = kn[k] * area[k];
  stiff_s[k] = ks[k] * area[k];
  stiff_m[k] = kn[k] * inertia[k];
  inv_area[k] = 1.0 / area[k];
  r_over_inertia[k] = r / inertia[k];
}

void Bonds::build_incidence(std::size_t n_particles) {
  fracmap::engine::build_incidence(n_particles, a, b, first_a, first_b, as_b);
}

}  // namespace fracmap::engine
