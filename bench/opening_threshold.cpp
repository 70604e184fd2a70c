// Opening threshold of a cohesionless band (Warpinski-Teufel, PHYSICS.md 6;
// the open-fractures issue, decisions 0015 and 0020). A band of broken bonds
// crosses a 50 mm specimen confined at (sigma_H, sigma_h) = (4, 2) MPa (or as
// given); the
// band's pores within `source` of its centre (a pressurised slot) are held
// at a pressure. Reading: the reach of the pressurised region (the held
// pores and those joined to them through open pairs) along the band from its
// centre, against half the band's half-length; sigma_n = sigma_h + dsigma
// sin^2(theta).
// - dry (default): the fluid too viscous to move; the held pressure ramps
//   from 0 to 4 sigma_n and the pressure at which the region first reaches
//   half the half-length is printed. A dry-tip propagation threshold
//   (decision 0020), not the opening condition.
// - --wet [viscosity_Pa_s [beta [seed [f... | t=MM | sx=MPa | sy=MPa |
//   theta=DEG]]]]: the slot ramps to f sigma_n (default f = 0.9, 1.1; beta 0:
//   the band has the rock's apertures; seed of the packing, default 4; t=MM
//   the band's width, default 2.5 mm; sx, sy the wall stresses, default 4
//   and 2 MPa; theta=DEG one angle only; mu=F the contact friction once
//   confined) over
//   10 k steps and is held for 60 k while the fluid permeates the band; the
//   reach and the band's pressure 9-11 mm from the centre are printed, each
//   after a line on the pairs that bar the front (bonded or touching), and
//   the band's contacts' mean normal force (2-8 mm out) over its dry value.
//   The opening condition (0020): that ratio 1 - f below f = 1, about 0 above.
//   opening_threshold [--wet [viscosity_Pa_s [beta [seed [f... | key=value]]]]]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include "bench/band_rig.h"

namespace fe = fracmap::engine;

namespace {

using band_rig::along;
using band_rig::band_contact_force;
using band_rig::band_sides;
using band_rig::hold;
using band_rig::Rig;
using band_rig::Sides;

band_rig::Settings g_set;  // the rig: walls, seed, band width, friction (key=value arguments)

bool make_rig(double theta, double viscosity, double beta, Rig& rig) {
  return band_rig::make_rig(g_set, theta, viscosity, beta, rig);
}

// Reach of the held pores' clusters along the band, m; -1 while the
// clusters are stale (just after a rebuild).
double held_reach(const Rig& rig) {
  const fe::FluidNetwork& net = *rig.net;
  if (net.cluster_of.size() != net.domain_count()) return -1.0;
  std::vector<std::uint8_t> held_cluster(net.cluster_count(), 0);
  for (std::size_t d = 0; d < net.held.size(); ++d) {
    if (!std::isnan(net.held[d])) held_cluster[net.cluster_of[d]] = 1;
  }
  double reach = 0.0;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    if (held_cluster[net.cluster_of[d]]) reach = std::max(reach, along(rig, d));
  }
  return reach;
}

// The pairs that bar the held clusters' way along the band: pipes in the band
// (within 1 mm of it) from a held cluster's pore to a pore outside it, at
// the front (within 2 mm of the reach). Prints how many are bonded (intact
// rock bonds: the band's own were broken) or touching without a bond, and the touching ones' mean
// normal stress over sigma_n (fn over the pair's contact width 2 min(r) t).
void print_front(const Rig& rig, double reach) {
  const fe::FluidNetwork& net = *rig.net;
  const fe::World& w = *rig.w;
  if (net.cluster_of.size() != net.domain_count()) return;
  std::vector<std::uint8_t> held_cluster(net.cluster_count(), 0);
  for (std::size_t d = 0; d < net.held.size(); ++d) {
    if (!std::isnan(net.held[d])) held_cluster[net.cluster_of[d]] = 1;
  }
  int bonded = 0, touching = 0, apart = 0;
  double stress = 0.0;
  for (std::size_t k = 0; k < net.pipe_p.size(); ++k) {
    if (net.pipe_b[k] < 0) continue;
    const auto a = static_cast<std::size_t>(net.pipe_a[k]), b = static_cast<std::size_t>(net.pipe_b[k]);
    if (held_cluster[net.cluster_of[a]] == held_cluster[net.cluster_of[b]]) continue;
    const std::uint32_t p = net.pipe_p[k], q = net.pipe_q[k];
    const double mx = 0.5 * (w.particles.x[p] + w.particles.x[q]), my = 0.5 * (w.particles.y[p] + w.particles.y[q]);
    if (!fe::in_band(rig.band, rig.cx, rig.cy, mx, my, 1e-3)) continue;
    const double along_m = std::fabs(fe::band_point(rig.band, rig.cx, rig.cy, mx, my).along);
    if (along_m < reach - 2e-3) continue;
    const std::int64_t bond = net.pipe_bond[k];
    if (bond >= 0 && w.bonds.intact[static_cast<std::size_t>(bond)]) {
      ++bonded;
      continue;
    }
    const std::uint32_t lo = std::min(p, q), hi = std::max(p, q);
    double fn = 0.0;
    bool touch = false;
    for (std::uint32_t c = w.contacts.first_a[lo]; c < w.contacts.first_a[lo + 1]; ++c) {
      if (w.contacts.b[c] != hi) continue;
      touch = w.contacts.touching[c] != 0;
      fn = w.contacts.fn[c];
    }
    if (!touch) {
      ++apart;
      continue;
    }
    ++touching;
    const double width = 2.0 * std::min(w.particles.radius[p], w.particles.radius[q]) * w.settings.thickness;
    stress += fn / width / rig.sigma_n;
  }
  std::printf("  front bonded=%d touching=%d mean_normal_over_sigma_n=%.3f apart_not_open=%d\n", bonded, touching,
              touching ? stress / touching : 0.0, apart);
}

double dry_opening_pressure(double theta, double source_half) {
  Rig rig;
  if (!make_rig(theta, 1e3, 0.0, rig)) return std::numeric_limits<double>::quiet_NaN();
  const double p_end = 4.0 * rig.sigma_n;
  const std::uint64_t ramp = 120000;
  for (std::uint64_t step = 1; step <= ramp && rig.w->health.ok(); ++step) {
    const double p = p_end * static_cast<double>(step) / static_cast<double>(ramp);
    hold(rig, source_half, p);
    rig.w->step();
    if (step % 100 == 0 && held_reach(rig) >= 0.5 * rig.band.half_length) return p;
  }
  return std::numeric_limits<double>::infinity();  // not open by 4 sigma_n
}

struct WetReading {
  double reach = 0.0;          // m
  double far_pressure = 0.0;   // -, mean band pressure 9-11 mm out over the slot's
  double seconds = 0.0;        // s, simulated
  double force_ratio = 0.0;    // -, band contacts' mean normal force over the dry one
  double slip = 0.0, opening = 0.0;  // m, the band's sides relative to dry (band_sides)
  bool ok = false;
};

WetReading wet_reach(double theta, double f, double viscosity, double beta, double source_half) {
  WetReading r;
  Rig rig;
  if (!make_rig(theta, viscosity, beta, rig)) return r;
  const double f_dry = band_contact_force(rig);
  const Sides dry = band_sides(rig);
  const double p_end = f * rig.sigma_n;
  const std::uint64_t ramp = 10000, held_steps = 60000;
  double reach = -1.0;
  for (std::uint64_t step = 1; step <= ramp + held_steps && rig.w->health.ok(); ++step) {
    const double p = p_end * std::min(1.0, static_cast<double>(step) / static_cast<double>(ramp));
    hold(rig, source_half, p);
    rig.w->step();
    r.seconds += rig.w->dt;
    if (step % 100 == 0) reach = std::max(reach, held_reach(rig));
  }
  r.ok = rig.w->health.ok();
  r.reach = reach;
  print_front(rig, reach);
  r.force_ratio = f_dry > 0.0 ? band_contact_force(rig) / f_dry : 0.0;
  const band_rig::Motion m = band_rig::motion(rig, dry, band_sides(rig));
  r.slip = m.slip;
  r.opening = m.opening;
  const fe::FluidNetwork& net = *rig.net;
  double sum = 0.0;
  int n = 0;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    const double a = along(rig, d);
    if (a < 0.009 || a > 0.011 || !fe::in_band(rig.band, rig.cx, rig.cy, net.cx[d], net.cy[d])) continue;
    sum += net.pressure[d];
    ++n;
  }
  r.far_pressure = n > 0 ? sum / n / p_end : 0.0;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const bool wet = argc > 1 && std::strcmp(argv[1], "--wet") == 0;
  const double viscosity = wet && argc > 2 ? std::atof(argv[2]) : 1e-3;
  const double beta = wet && argc > 3 ? std::atof(argv[3]) : 0.0;
  if (wet && argc > 4) g_set.seed = static_cast<std::uint64_t>(std::atoll(argv[4]));
  std::vector<double> fs;
  double only_theta = -1.0;
  for (int k = 5; wet && k < argc; ++k) {
    if (std::strncmp(argv[k], "t=", 2) == 0) {
      g_set.thickness = 1e-3 * std::atof(argv[k] + 2);
    } else if (std::strncmp(argv[k], "sx=", 3) == 0) {
      g_set.sigma_x = 1e6 * std::atof(argv[k] + 3);
    } else if (std::strncmp(argv[k], "sy=", 3) == 0) {
      g_set.sigma_y = 1e6 * std::atof(argv[k] + 3);
    } else if (std::strncmp(argv[k], "mu=", 3) == 0) {
      g_set.friction = std::atof(argv[k] + 3);
    } else if (std::strncmp(argv[k], "theta=", 6) == 0) {
      only_theta = std::atof(argv[k] + 6);
    } else {
      fs.push_back(std::atof(argv[k]));
    }
  }
  if (fs.empty()) fs = {0.9, 1.1};
  for (double theta_deg : {30.0, 60.0, 90.0}) {
    if (only_theta >= 0.0 && theta_deg != only_theta) continue;
    const double theta = theta_deg * 3.141592653589793 / 180.0;
    const double sigma_n = g_set.sigma_y + (g_set.sigma_x - g_set.sigma_y) * std::sin(theta) * std::sin(theta);
    if (!wet) {
      for (double source_half : {0.0, 3e-3}) {
        const double p = dry_opening_pressure(theta, source_half);
        std::printf("opening_over_sigma_n theta=%.0f source_mm=%.0f sigma_n_MPa=%.3f value=%.3f\n", theta_deg,
                    2e3 * source_half, sigma_n / 1e6, p / sigma_n);
      }
      continue;
    }
    for (double f : fs) {
      const WetReading r = wet_reach(theta, f, viscosity, beta, 3e-3);
      std::printf(
          "wet_reach seed=%llu width_mm=%.1f theta=%.0f f=%.2f viscosity=%.3g beta=%.3g sigma_n_MPa=%.3f ok=%d t_s=%.4g "
          "far_pressure_over_held=%.3f reach_mm=%.2f opened=%d band_force_over_dry=%.3f slip_um=%.2f "
          "opening_um=%.2f\n",
          static_cast<unsigned long long>(g_set.seed), 1e3 * g_set.thickness, theta_deg, f, viscosity, beta, sigma_n / 1e6, r.ok ? 1 : 0, r.seconds, r.far_pressure, 1e3 * r.reach,
          r.reach >= 0.01 ? 1 : 0, r.force_ratio, 1e6 * r.slip, 1e6 * r.opening);
      std::fflush(stdout);
    }
  }
  return 0;
}
