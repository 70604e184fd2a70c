// Opening threshold of a cohesionless band (Warpinski-Teufel, PHYSICS.md 6;
// the open-fractures issue, decision 0015). A band of broken bonds crosses a
// 50 mm specimen confined at (sigma_H, sigma_h) = (4, 2) MPa; the band's pores
// within `source` of its centre (a pressurised slot) are held at a pressure
// rising slowly from 0 to 4 sigma_n, the fluid too viscous to diffuse
// meanwhile. Prints the pressure at which the pressurised region (the held
// pores and those joined to them through open pairs) first reaches
// half the band's half-length from its centre, against sigma_n = sigma_h +
// dsigma sin^2(theta), for a one-pore source and a 6 mm slot. The prediction
// (decision 0015) was sigma_n within 10 %; this is a measurement, not a
// test, because the model does not meet it.
//   opening_threshold
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "engine/fluid.h"
#include "engine/genesis.h"
#include "engine/materials.h"
#include "engine/prefracture.h"
#include "engine/vec.h"
#include "engine/world.h"

namespace fe = fracmap::engine;

namespace {

double opening_pressure(double theta, double sigma_H, double sigma_h, double source_half) {
  fe::SpecimenSpec s;
  s.width = s.height = 0.05;
  s.radius_min = 0.5e-3;
  s.seed = 4;
  static const fe::Specimen sp = fe::make_specimen(fe::find_calibrated("lab", "fast")->micro, s);
  fe::WorldSettings ws;
  auto w = fe::make_world(sp, ws);
  const double cx = 0.5 * (sp.walls[fe::kLeft] + sp.walls[fe::kRight]);
  const double cy = 0.5 * (sp.walls[fe::kBottom] + sp.walls[fe::kTop]);
  fe::PreFracture band;
  band.theta = theta;
  band.distance = 0.0;
  band.half_length = 0.02;
  band.thickness = 2.5e-3;
  for (std::size_t k = 0; k < w->bonds.size(); ++k) {
    const std::uint32_t a = w->bonds.a[k], b = w->bonds.b[k];
    double mx = 0.5 * (w->particles.x[a] + w->particles.x[b]);
    double my = 0.5 * (w->particles.y[a] + w->particles.y[b]);
    if (fe::in_band(band, cx, cy, mx, my)) w->bonds.intact[k] = 0;
  }
  for (std::size_t k = 0; k < 4; ++k) {
    w->walls.mode[k] = fe::WallMode::servo;
    w->walls.target[k] = k < 2 ? sigma_H : sigma_h;
  }
  w->invalidate();
  fe::run_to_equilibrium(*w, 1e-3, 0.02, 200000, 100);
  if (!w->health.ok()) return std::numeric_limits<double>::quiet_NaN();
  fe::FluidNetwork net;
  net.params.viscosity = 1e3;  // no diffusion over the ramp
  net.params.bulk_modulus = 2e9;
  net.params.borehole_x = 10.0;  // no borehole
  net.params.borehole_y = 10.0;
  fe::build_fluid_network(*w, 1e-15, net);
  w->fluid = &net;
  w->clear_topology_changed();
  w->compute_timestep();
  const double ux = std::cos(theta), uy = std::sin(theta);
  // The source: the pore nearest the band's centre and the band's pores
  // within source_half of it along the band.
  auto hold = [&](double p) {
    if (net.held.size() != net.domain_count()) {
      net.held.assign(net.domain_count(), std::numeric_limits<double>::quiet_NaN());
    }
    std::size_t nearest = 0;
    double best = 1e300;
    for (std::size_t d = 0; d < net.domain_count(); ++d) {
      double rx = net.cx[d] - cx, ry = net.cy[d] - cy;
      double dist = fe::length(rx, ry);
      if (dist < best) {
        best = dist;
        nearest = d;
      }
      if (std::fabs(rx * ux + ry * uy) < source_half && fe::in_band(band, cx, cy, net.cx[d], net.cy[d])) {
        net.held[d] = p;
      }
    }
    net.held[nearest] = p;
  };
  const double sigma_n = sigma_h + (sigma_H - sigma_h) * std::sin(theta) * std::sin(theta);
  const double p_end = 4.0 * sigma_n;
  const std::uint64_t ramp = 120000;
  for (std::uint64_t step = 1; step <= ramp && w->health.ok(); ++step) {
    const double p = p_end * static_cast<double>(step) / static_cast<double>(ramp);
    hold(p);  // again each step: a rebuild renumbers the pores and clears `held`
    w->step();
    if (step % 100 != 0) continue;
    // The pressurised region: the clusters of the held pores.
    if (net.cluster_of.size() != net.domain_count()) continue;
    std::vector<std::uint8_t> held_cluster(net.cluster_count(), 0);
    for (std::size_t d = 0; d < net.held.size(); ++d) {
      if (!std::isnan(net.held[d])) held_cluster[net.cluster_of[d]] = 1;
    }
    double reach = 0.0;
    for (std::size_t d = 0; d < net.domain_count(); ++d) {
      if (!held_cluster[net.cluster_of[d]]) continue;
      reach = std::max(reach, std::fabs((net.cx[d] - cx) * ux + (net.cy[d] - cy) * uy));
    }
    if (reach >= 0.5 * band.half_length) {
      return p;
    }
  }
  return std::numeric_limits<double>::infinity();  // not open by 4 sigma_n
}

}  // namespace

int main() {
  const double sigma_H = 4e6, sigma_h = 2e6;
  for (double theta_deg : {30.0, 60.0, 90.0}) {
    const double theta = theta_deg * 3.141592653589793 / 180.0;
    const double sigma_n = sigma_h + (sigma_H - sigma_h) * std::sin(theta) * std::sin(theta);
    for (double source_half : {0.0, 3e-3}) {
      const double p = opening_pressure(theta, sigma_H, sigma_h, source_half);
      std::printf("opening_over_sigma_n theta=%.0f source_mm=%.0f sigma_n_MPa=%.3f value=%.3f\n", theta_deg,
                  2e3 * source_half, sigma_n / 1e6, p / sigma_n);
    }
  }
  return 0;
}
