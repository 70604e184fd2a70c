#pragma once
// The two calls the mechanical step makes into the pore fluid. The world
// includes this header, not fluid.h: it never sees the network's
// internals, and the fluid's stiffness is computed from plain particle
// data. Defined in fluid_flow.cpp.
#include <cstddef>
#include <vector>

namespace fracmap::engine {

class World;
struct FluidNetwork;
struct Particles;

// Adds the pore fluid's stiffness on each particle to kt (N/m): moving a
// boundary particle by dx changes its cluster's volume by about
// t (l_in + l_out) dx, so K_f (t (l_in + l_out))^2 / V on that particle
// (t: the thickness, m). Parallel over domains, then gathered per particle
// in the serial order: the same bits at any thread count.
void add_fluid_stiffness(FluidNetwork& net, const Particles& particles, double thickness,
                         int threads, std::size_t grain, std::vector<double>& kt);

// One fluid step of length dt: apertures, flow (explicit, sub-cycled or
// implicit as stability requires), injection, pressure from mass and the
// mechanical volume, and pressure forces into particles.ext_fx/ext_fy.
// Returns false when pressure became non-finite.
bool fluid_step(World& w, FluidNetwork& net, double dt);

}  // namespace fracmap::engine
