// Fluid network: the pressure forces on the particles bounding each pore
// and the pore fluid's stiffness on them (PHYSICS.md 2). One thread adds
// domain by domain; more compute each edge end's share per domain and
// gather them per particle in the serial order (the same bits).
#include <algorithm>
#include <cmath>

#include "engine/fluid.h"
#include "engine/fluid_coupling.h"
#include "engine/parallel.h"
#include "engine/vec.h"
#include "engine/world.h"

namespace fracmap::engine {

namespace {

// The pressure force of domain d (pressure pr) on the two ends of its edge
// k: `add(side, particle, fx, fy)`, side 0 the start vertex, then side 1 the
// far one. Nothing for a zero pressure or an edge of zero length.
template <class Add>
void edge_shares(const Particles& p, const FluidNetwork& net, double t, std::size_t d, double pr,
                 std::uint32_t k, const Add& add) {
  if (pr == 0.0) return;
  const std::uint32_t b0 = net.first[d], n = net.first[d + 1] - b0;
  const std::uint32_t v = net.vertex[b0 + k], wv = net.vertex[b0 + next_around(k, n)];
  double ex = p.x[wv] - p.x[v], ey = p.y[wv] - p.y[v];
  const double len = std::sqrt(ex * ex + ey * ey);
  if (!(len > 0.0)) return;
  ex /= len;
  ey /= len;
  // Outward normal of a counter-clockwise boundary: the right side.
  const double nx = ey, ny = -ex;
  const double gap = len - p.radius[v] - p.radius[wv];
  const double lv = std::clamp(p.radius[v] + 0.5 * gap, 0.0, len);
  const double lw = len - lv;
  add(0, v, pr * t * lv * nx, pr * t * lv * ny);
  add(1, wv, pr * t * lw * nx, pr * t * lw * ny);
}

// The fluid stiffness at each vertex slot of domain d: `add(slot, v, k)`.
template <class Add>
void domain_stiffness(const FluidNetwork& net, const Particles& p, double t, std::size_t d,
                      const Add& add) {
  const double kf = net.params.bulk_modulus;
  const std::uint32_t b0 = net.first[d];
  const std::uint32_t* vert = net.vertex.data() + b0;
  const std::uint32_t nv = net.first[d + 1] - b0;
  if (nv == 0) return;
  // Edge k joins vertices k and k+1; l_in of vertex k is edge k-1, the
  // l_out of the vertex before it.
  double prev = length(p.x[vert[0]] - p.x[vert[nv - 1]], p.y[vert[0]] - p.y[vert[nv - 1]]);
  for (std::uint32_t k = 0; k < nv; ++k) {
    std::uint32_t v = vert[k], x = vert[next_around(k, nv)];
    const double edge = length(p.x[x] - p.x[v], p.y[x] - p.y[v]);
    double lin = std::min(p.radius[v], prev);
    double lout = std::min(p.radius[v], edge);
    double arm = t * (lin + lout);
    add(b0 + k, v, kf * arm * arm / net.volume[d]);
    prev = edge;
  }
}

}  // namespace

// Pressure forces on the particles bounding each domain. One thread: added
// edge by edge. More: each edge's two shares per domain (parallel), written
// where their particles' sums read them (end_rank), then summed per particle
// in the serial order (parallel). An end that added nothing holds +0.0,
// which leaves any sum as it was.
void pressure_forces(World& w, FluidNetwork& net) {
  Particles& p = w.particles;
  const double t = w.settings.thickness;
  const int threads = w.settings.threads;
  const std::size_t grain = w.settings.grain;
  if (threads <= 1) {
    std::fill(p.ext_fx.begin(), p.ext_fx.end(), 0.0);
    std::fill(p.ext_fy.begin(), p.ext_fy.end(), 0.0);
    for (std::size_t d = 0; d < net.domain_count(); ++d) {
      const double pr = net.pressure[d];
      if (pr == 0.0) continue;
      const std::uint32_t n = net.first[d + 1] - net.first[d];
      for (std::uint32_t k = 0; k < n; ++k) {
        edge_shares(p, net, t, d, pr, k, [&](int, std::uint32_t i, double fx, double fy) {
          p.ext_fx[i] += fx;
          p.ext_fy[i] += fy;
        });
      }
    }
    return;
  }
  double* f = net.end_force.data();
  parallel_for_range(net.domain_count(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t d = begin; d < end; ++d) {
      const double pr = net.pressure[d];
      const std::uint32_t b0 = net.first[d], n = net.first[d + 1] - b0;
      for (std::uint32_t k = 0; k < n; ++k) {
        const std::size_t s = b0 + k;
        const std::size_t at[2] = {2 * static_cast<std::size_t>(net.end_rank[2 * s]),
                                   2 * static_cast<std::size_t>(net.end_rank[2 * s + 1])};
        f[at[0]] = f[at[0] + 1] = f[at[1]] = f[at[1] + 1] = 0.0;
        edge_shares(p, net, t, d, pr, k, [&](int side, std::uint32_t, double fx, double fy) {
          f[at[side]] = fx;
          f[at[side] + 1] = fy;
        });
      }
    }
  }, grain);
  parallel_for_range(p.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      double fx = 0.0, fy = 0.0;
      for (std::uint32_t e = net.particle_end_first[i]; e < net.particle_end_first[i + 1]; ++e) {
        fx += f[2 * static_cast<std::size_t>(e)];
        fy += f[2 * static_cast<std::size_t>(e) + 1];
      }
      p.ext_fx[i] = fx;
      p.ext_fy[i] = fy;
    }
  }, grain);
}


void add_fluid_stiffness(FluidNetwork& net, const Particles& p, double thickness, int threads,
                         std::size_t grain, std::vector<double>& kt) {
  // Per domain, with the domain's own volume: a cluster's coherent mode
  // (all its walls moving together) is about as stiff as one of its pores.
  if (threads <= 1) {
    for (std::size_t d = 0; d < net.domain_count(); ++d) {
      domain_stiffness(net, p, thickness, d, [&](std::size_t, std::uint32_t v, double k) { kt[v] += k; });
    }
    return;
  }
  // A vertex slot s is the start of edge s (end 2s); the far ends add nothing.
  double* ks = net.end_stiffness.data();
  parallel_for_range(net.domain_count(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t d = begin; d < end; ++d) {
      domain_stiffness(net, p, thickness, d, [&](std::size_t slot, std::uint32_t, double k) {
        ks[net.end_rank[2 * slot]] = k;
        ks[net.end_rank[2 * slot + 1]] = 0.0;
      });
    }
  }, grain);
  parallel_for_range(p.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      double k = kt[i];
      for (std::uint32_t e = net.particle_end_first[i]; e < net.particle_end_first[i + 1]; ++e) k += ks[e];
      kt[i] = k;
    }
  }, grain);
}

}  // namespace fracmap::engine
