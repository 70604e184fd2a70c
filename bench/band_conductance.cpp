// How much a pre-fracture band channels fluid: steady flow along the band
// of a scene's specimen, pressure held at 1 Pa on the band's domains near
// one end and 0 near the other, solved on the whole pipe network (rock
// included) by conjugate gradients, for several beta. Prints the flow
// against beta = 1 (a band no more permeable than the rock):
//   band_flow_ratio beta=<b> value=<ratio>
// Apertures are the unloaded residual ones (w0*beta in the band): the ratio
// of conductances, not a loaded permeability.
// Usage: band_conductance SCENE [SPECIMEN_CACHE_DIR]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "engine/fluid.h"
#include "engine/genesis.h"
#include "engine/prefracture.h"
#include "engine/simulation.h"
#include "engine/world.h"
#include "studies/scene_file.h"
#include "studies/specimen_cache.h"

namespace fe = fracmap::engine;

namespace {

// Pipes as a symmetric sparse matrix of conductances between domains.
struct Graph {
  std::vector<std::size_t> first;  // CSR over domains
  std::vector<std::size_t> other;
  std::vector<double> c;           // m^3/(Pa s) per metre
};

Graph graph_of(const fe::FluidNetwork& net, double viscosity) {
  const std::size_t nd = net.domain_count();
  std::vector<std::vector<std::pair<std::size_t, double>>> adj(nd);
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (net.pipe_b[k] < 0) continue;  // sealed outer boundary
    auto a = static_cast<std::size_t>(net.pipe_a[k]), b = static_cast<std::size_t>(net.pipe_b[k]);
    double len = std::max(std::hypot(net.cx[a] - net.cx[b], net.cy[a] - net.cy[b]), 1e-9);
    double w = net.pipe_w0[k];
    double c = w * w * w / (12.0 * viscosity * len);
    adj[a].push_back({b, c});
    adj[b].push_back({a, c});
  }
  Graph g;
  g.first.push_back(0);
  for (const auto& row : adj) {
    for (const auto& [j, c] : row) {
      g.other.push_back(j);
      g.c.push_back(c);
    }
    g.first.push_back(g.other.size());
  }
  return g;
}

// Flow out of the held-at-1 domains with held pressures `held` (NaN: free).
double steady_flow(const Graph& g, const std::vector<double>& held) {
  const std::size_t n = held.size();
  auto is_free = [&](std::size_t i) { return std::isnan(held[i]); };
  // A x = b on the free domains: A x_i = sum c (x_i - x_j) over free j,
  // b_i = sum c p_j over held j.
  auto apply = [&](const std::vector<double>& x, std::vector<double>& y) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!is_free(i)) {
        y[i] = 0.0;
        continue;
      }
      double s = 0.0;
      for (std::size_t e = g.first[i]; e < g.first[i + 1]; ++e) {
        std::size_t j = g.other[e];
        s += g.c[e] * (x[i] - (is_free(j) ? x[j] : 0.0));
      }
      y[i] = s;
    }
  };
  std::vector<double> b(n, 0.0), x(n, 0.0), r(n), p(n), ap(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_free(i)) continue;
    for (std::size_t e = g.first[i]; e < g.first[i + 1]; ++e) {
      std::size_t j = g.other[e];
      if (!is_free(j)) b[i] += g.c[e] * held[j];
    }
  }
  r = b;
  p = r;
  double rr = std::inner_product(r.begin(), r.end(), r.begin(), 0.0);
  const double stop = 1e-24 * rr;
  for (int it = 0; it < 20000 && rr > stop; ++it) {
    apply(p, ap);
    double alpha = rr / std::inner_product(p.begin(), p.end(), ap.begin(), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * ap[i];
    }
    double rr1 = std::inner_product(r.begin(), r.end(), r.begin(), 0.0);
    for (std::size_t i = 0; i < n; ++i) p[i] = r[i] + (rr1 / rr) * p[i];
    rr = rr1;
  }
  double q = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (is_free(i) || held[i] != 1.0) continue;
    for (std::size_t e = g.first[i]; e < g.first[i + 1]; ++e) {
      std::size_t j = g.other[e];
      q += g.c[e] * (1.0 - (is_free(j) ? x[j] : held[j]));
    }
  }
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: band_conductance SCENE [SPECIMEN_CACHE_DIR]\n");
    return 2;
  }
  fe::Scene scene = fracmap::study::load_scene_file(argv[1]);
  if (scene.prefractures.empty()) {
    std::fprintf(stderr, "the scene has no pre-fracture\n");
    return 2;
  }
  fracmap::study::SpecimenCache cache{argc > 2 ? argv[2] : ""};
  auto specimen = cache.get(scene.material, scene.specimen, 2);
  fe::WorldSettings ws;
  auto w = fe::make_world(*specimen, ws);
  const double cx = 0.5 * (specimen->walls[0] + specimen->walls[1]);
  const double cy = 0.5 * (specimen->walls[2] + specimen->walls[3]);
  if (scene.borehole_radius > 0.0) fe::cut_borehole(*w, cx, cy, scene.borehole_radius);
  const fe::PreFracture band = scene.prefractures.front();
  const double ux = std::cos(band.theta), uy = std::sin(band.theta);
  const double end_zone = 0.004;  // m: held domains within this of each band end
  std::printf("scene %s: %zu disks, band theta %.0f deg, %.0f x %.1f mm\n", argv[1],
              w->particles.size(), band.theta * 180.0 / 3.141592653589793,
              2e3 * band.half_length, 1e3 * band.thickness);
  double q1 = 0.0;
  for (double beta : {1.0, 2.0, 4.0, 10.0, 20.0}) {
    fe::FluidNetwork net;
    net.params.bands = {band};
    net.params.bands[0].aperture_ratio = beta;
    net.params.band_origin_x = cx;
    net.params.band_origin_y = cy;
    net.params.borehole_x = cx;
    net.params.borehole_y = cy;
    fe::build_fluid_network(*w, scene.fluid.permeability, net);
    std::vector<double> held(net.domain_count(), std::nan(""));
    std::size_t in_band = 0;
    for (std::size_t d = 0; d < net.domain_count(); ++d) {
      if (!fe::in_band(band, cx, cy, net.cx[d], net.cy[d])) continue;
      ++in_band;
      double along = (net.cx[d] - cx - band.distance) * ux + (net.cy[d] - cy) * uy;
      if (along < -band.half_length + end_zone) held[d] = 1.0;
      if (along > band.half_length - end_zone) held[d] = 0.0;
    }
    double q = steady_flow(graph_of(net, scene.fluid.viscosity), held);
    if (beta == 1.0) q1 = q;
    std::printf("band_flow_ratio beta=%g value=%.4g  (band domains %zu, flow %.4g m^2/s per Pa)\n",
                beta, q1 > 0.0 ? q / q1 : 0.0, in_band, q);
  }
  return 0;
}
