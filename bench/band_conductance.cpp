// How much a pre-fracture band channels fluid: steady flow along the band
// of a scene's specimen, pressure held on the band's domains near one end
// and 0 near the other (FluidNetwork::held, as the Darcy test holds its
// faces), reached by the engine's own implicit fluid steps over the whole
// network, rock included, for several beta. Prints the flow against
// beta = 1 (a band no more permeable than the rock):
//   band_flow_ratio beta=<b> value=<ratio>
// Apertures are the unloaded residual ones (w0*beta in the band, F0 taken
// infinite): the ratio of conductances, not a loaded permeability.
// Usage: band_conductance SCENE [SPECIMEN_CACHE_DIR]
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "engine/fluid.h"
#include "engine/genesis.h"
#include "engine/grading.h"
#include "engine/prefracture.h"
#include "engine/world.h"
#include "studies/scene_file.h"
#include "studies/specimen_cache.h"

namespace fe = fracmap::engine;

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
  auto specimen = cache.get(scene.material, fe::genesis_spec(scene), 2);
  fe::WorldSettings ws;
  auto w = fe::make_world(*specimen, ws);
  const double cx = 0.5 * (specimen->walls[0] + specimen->walls[1]);
  const double cy = 0.5 * (specimen->walls[2] + specimen->walls[3]);
  if (scene.borehole_radius > 0.0) fe::cut_borehole(*w, cx, cy, scene.borehole_radius);
  // Grains held still: the network's geometry alone.
  for (auto& f : w->particles.fixed) f = 1;
  w->step();
  w->clear_topology_changed();
  const fe::PreFracture band = scene.prefractures.front();
  const double ux = std::cos(band.theta), uy = std::sin(band.theta);
  const double end_zone = 0.004;  // m: held domains within this of each band end
  const double p_in = 1e6;        // Pa
  std::printf("scene %s: %zu disks, band theta %.0f deg, %.0f x %.1f mm\n", argv[1],
              w->particles.size(), band.theta * 180.0 / 3.141592653589793,
              2e3 * band.half_length, 1e3 * band.thickness);
  double q1 = 0.0;
  for (double beta : {1.0, 2.0, 4.0, 10.0, 20.0}) {
    fe::FluidNetwork net;
    net.params.viscosity = scene.fluid.viscosity;
    net.params.bulk_modulus = scene.fluid.bulk_modulus;
    net.params.aperture_force = 1e300;
    net.params.bands = {band};
    net.params.bands[0].aperture_ratio = beta;
    net.params.band_origin_x = cx;
    net.params.band_origin_y = cy;
    net.params.borehole_x = cx;
    net.params.borehole_y = cy;
    fe::build_fluid_network(*w, scene.fluid.permeability, net);
    net.held.assign(net.domain_count(), std::numeric_limits<double>::quiet_NaN());
    std::size_t in_band = 0;
    for (std::size_t d = 0; d < net.domain_count(); ++d) {
      if (!fe::in_band(band, cx, cy, net.cx[d], net.cy[d])) continue;
      ++in_band;
      double along = (net.cx[d] - cx - band.distance) * ux + (net.cy[d] - cy) * uy;
      if (along < -band.half_length + end_zone) net.held[d] = p_in;
      if (along > band.half_length - end_zone) net.held[d] = 0.0;
    }
    // Backward Euler over steps far longer than the block's diffusion time:
    // the steady state.
    for (int s = 0; s < 20; ++s) {
      if (!fe::fluid_step(*w, net, 1e6)) {
        std::fprintf(stderr, "fluid step failed at beta %g\n", beta);
        return 1;
      }
    }
    // Flow out of the held-high domains into the others, m^2/s per metre.
    double q = 0.0;
    for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
      if (net.pipe_b[k] < 0) continue;
      auto a = static_cast<std::size_t>(net.pipe_a[k]), b = static_cast<std::size_t>(net.pipe_b[k]);
      bool ha = net.held[a] == p_in, hb = net.held[b] == p_in;
      if (ha == hb) continue;
      double flow = net.pipe_conductance[k] * (net.pressure[a] - net.pressure[b]);
      q += ha ? flow : -flow;
    }
    q /= p_in;
    if (beta == 1.0) q1 = q;
    std::printf("band_flow_ratio beta=%g value=%.4g  (band domains %zu, flow %.4g m^2/s per Pa)\n",
                beta, q1 > 0.0 ? q / q1 : 0.0, in_band, q);
  }
  return 0;
}
