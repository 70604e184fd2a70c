// Dilatant hardening of a slipping band (issue 17; decision 0023, third
// setup). A band of broken bonds at 30 deg through a 50 mm lab-fast block
// at (4, 2) MPa is pressurised drained (every band pore held) to f sigma_n
// over 10 k steps and held 10 k; then three copies go on for 40 k steps:
// - drained: the band's pores still held at f sigma_n;
// - undrained: holds released, viscosity 1e3 Pa s (no flow over the run),
//   suction kept;
// - undrained with cavitation (P >= 0).
// With `shear=MPa` the left/right walls' target rises by that much at the
// switch (a shear increment on the band). Printed per copy: the band's slip
// and opening over the 40 k steps (bench/band_rig.h band_sides), the band
// pores' mean and lowest pressure at the end over the held value, and the
// band contacts' mean normal force over its dry value.
//   dilatant_hardening [f] [shear=MPa] [seed=N]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "bench/band_rig.h"

namespace fe = fracmap::engine;

namespace {

enum class Branch { drained, undrained, undrained_cavitation };

const char* name(Branch b) {
  switch (b) {
    case Branch::drained: return "drained";
    case Branch::undrained: return "undrained";
    case Branch::undrained_cavitation: return "undrained_cavitation";
  }
  return "?";
}

void run(const band_rig::Settings& set, double f, double shear, Branch branch) {
  const double theta = 30.0 * 3.141592653589793 / 180.0;
  band_rig::Rig rig;
  if (!band_rig::make_rig(set, theta, 1e-3, 4.0, rig)) {
    std::printf("hardening branch=%s ok=0 (confinement failed)\n", name(branch));
    return;
  }
  fe::World& w = *rig.w;
  fe::FluidNetwork& net = *rig.net;
  net.params.cavitation = branch == Branch::undrained_cavitation;
  const double f_dry = band_rig::band_contact_force(rig);
  const band_rig::Sides dry = band_rig::band_sides(rig);
  const double held = f * rig.sigma_n;
  const std::uint64_t ramp = 10000, settle = 10000, after = 40000;
  for (std::uint64_t step = 1; step <= ramp + settle && w.health.ok(); ++step) {
    band_rig::hold(rig, rig.band.half_length, held * std::min(1.0, static_cast<double>(step) / ramp));
    w.step();
  }
  const band_rig::Sides at_switch = band_rig::band_sides(rig);
  if (branch != Branch::drained) {
    net.held.assign(net.domain_count(), std::numeric_limits<double>::quiet_NaN());
    net.params.viscosity = 1e3;
  }
  if (shear > 0.0) {
    w.walls.target[fe::kLeft] += shear;
    w.walls.target[fe::kRight] += shear;
  }
  w.compute_timestep();
  double t = 0.0;
  for (std::uint64_t step = 1; step <= after && w.health.ok(); ++step) {
    if (branch == Branch::drained) band_rig::hold(rig, rig.band.half_length, held);
    w.step();
    t += w.dt;
  }
  const band_rig::Motion before = band_rig::motion(rig, dry, at_switch);
  const band_rig::Motion m = band_rig::motion(rig, at_switch, band_rig::band_sides(rig));
  double sum = 0.0, lowest = std::numeric_limits<double>::infinity();
  int n = 0;
  for (std::size_t d = 0; d < net.domain_count(); ++d) {
    if (band_rig::along(rig, d) > 0.015 || !fe::in_band(rig.band, rig.cx, rig.cy, net.cx[d], net.cy[d])) continue;
    sum += net.pressure[d];
    lowest = std::min(lowest, net.pressure[d]);
    ++n;
  }
  std::printf(
      "hardening branch=%s f=%.2f shear_MPa=%.2f seed=%llu ok=%d t_s=%.4g slip_before_um=%.2f "
      "opening_before_um=%.2f slip_um=%.3f opening_um=%.3f band_pressure_over_held=%.3f "
      "lowest_over_held=%.3f band_force_over_dry=%.3f band_pores=%d\n",
      name(branch), f, shear / 1e6, static_cast<unsigned long long>(set.seed), w.health.ok() ? 1 : 0, t,
      1e6 * before.slip, 1e6 * before.opening, 1e6 * m.slip, 1e6 * m.opening, n > 0 ? sum / n / held : 0.0,
      n > 0 ? lowest / held : 0.0, f_dry > 0.0 ? band_rig::band_contact_force(rig) / f_dry : 0.0, n);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  band_rig::Settings set;
  double f = 0.9, shear = 0.0;
  for (int k = 1; k < argc; ++k) {
    if (std::strncmp(argv[k], "shear=", 6) == 0) {
      shear = 1e6 * std::atof(argv[k] + 6);
    } else if (std::strncmp(argv[k], "seed=", 5) == 0) {
      set.seed = static_cast<std::uint64_t>(std::atoll(argv[k] + 5));
    } else {
      f = std::atof(argv[k]);
    }
  }
  for (Branch b : {Branch::drained, Branch::undrained, Branch::undrained_cavitation}) run(set, f, shear, b);
  return 0;
}
