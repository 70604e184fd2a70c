#pragma once
// Particle store: rigid disks, structure of arrays. Index i is the particle
// id inside one world; every array has size() entries. Per metre of
// thickness t: masses in kg, forces in N, moments in N*m (t enters through
// mass = rho*pi*r^2*t).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace fracmap::engine {

struct Particles {
  std::vector<double> x, y;          // m, centre position
  std::vector<double> vx, vy;        // m/s, velocity at the half step t - dt/2
  std::vector<double> rot;           // rad, accumulated rotation
  std::vector<double> omega;         // rad/s, angular velocity at t - dt/2
  std::vector<double> fx, fy;        // N, resultant force at t (after gather)
  std::vector<double> moment;        // N*m, resultant moment at t
  std::vector<double> ext_fx, ext_fy;// N, external force this step (fluid pressure, walls)
  std::vector<double> radius;        // m
  std::vector<double> mass;          // kg, includes mass scaling
  std::vector<double> inertia;       // kg*m^2, includes mass scaling
  std::vector<double> x_ref, y_ref;  // m, position at the last neighbour rebuild
  std::vector<std::uint8_t> fixed;   // 1: velocity prescribed, not integrated

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);
  // Appends a disk at rest; returns its index.
  std::size_t add(double px, double py, double r);
  // Sets mass and inertia from radius: m = s*rho*pi*r^2*t, I = m*r^2/2.
  void set_mass(double density, double thickness, double mass_scaling);
  // Keeps particles with keep[i] != 0; returns old->new index (-1 removed).
  std::vector<std::int64_t> compact(const std::vector<std::uint8_t>& keep);
};

}  // namespace fracmap::engine
