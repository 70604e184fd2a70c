#include "engine/particles.h"

namespace fracmap::engine {

void Particles::resize(std::size_t n) {
  for (auto* v : {&x, &y, &vx, &vy, &rot, &omega, &fx, &fy, &moment, &ext_fx, &ext_fy, &radius,
                  &mass, &inertia, &x_ref, &y_ref}) {
    v->resize(n, 0.0);
  }
  fixed.resize(n, 0);
}

std::size_t Particles::add(double px, double py, double r) {
  std::size_t i = size();
  resize(i + 1);
  x[i] = px;
  y[i] = py;
  x_ref[i] = px;
  y_ref[i] = py;
  radius[i] = r;
  return i;
}

void Particles::set_mass(double density, double thickness, double mass_scaling) {
  constexpr double kPi = 3.141592653589793;
  for (std::size_t i = 0; i < size(); ++i) {
    double m = mass_scaling * density * kPi * radius[i] * radius[i] * thickness;
    mass[i] = m;
    inertia[i] = 0.5 * m * radius[i] * radius[i];
  }
}

std::vector<std::int64_t> Particles::compact(const std::vector<std::uint8_t>& keep) {
  std::vector<std::int64_t> map(size(), -1);
  std::size_t n = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (!keep[i]) continue;
    map[i] = static_cast<std::int64_t>(n);
    if (n != i) {
      for (auto* v : {&x, &y, &vx, &vy, &rot, &omega, &fx, &fy, &moment, &ext_fx, &ext_fy,
                      &radius, &mass, &inertia, &x_ref, &y_ref}) {
        (*v)[n] = (*v)[i];
      }
      fixed[n] = fixed[i];
    }
    ++n;
  }
  resize(n);
  return map;
}

}  // namespace fracmap::engine
