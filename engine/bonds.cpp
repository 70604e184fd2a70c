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
                  &failure_ratio, &force_x, &force_y, &moment_a, &moment_b}) {
    v->resize(n, 0.0);
  }
  intact.resize(n, 0);
  in_band.resize(n, 0);
}

void Bonds::build_incidence(std::size_t n_particles) {
  fracmap::engine::build_incidence(n_particles, a, b, first_a, first_b, as_b);
}

}  // namespace fracmap::engine
