// Leak-off slope in the 1D regime (decision 0021): a 50 mm half-slot
// through a 2 mm borehole in a fixed 160 x 60 mm lab-fast specimen, held at
// 0.1 MPa, uniform apertures. Carter's law predicts d log V / d log t = 1/2
// while the diffusion length is short against the slot and long against a
// pore; prints the slope over diffusion lengths 4-10 mm, the local slopes of
// its four parts, and the Carter coefficient.
//   leak_off_slope
#include <cstdio>

#include "engine/genesis.h"
#include "engine/labtest.h"
#include "engine/materials.h"

namespace fe = fracmap::engine;

int main() {
  fe::SpecimenSpec s;
  s.width = 0.16;
  s.height = 0.06;
  s.radius_min = 0.5e-3;
  s.seed = 3;
  const fe::Specimen sp = fe::make_specimen(fe::find_calibrated("lab", "fast")->micro, s);
  fe::LeakOffOptions o;
  o.half_length = 50e-3;
  o.borehole_radius = 2e-3;
  o.cut = 2.2;  // two disks (radii up to 2 r_min) cannot bridge it: one slot domain
  o.length_lo = 4e-3;
  o.length_hi = 10e-3;
  const fe::LeakOffResult r = fe::leak_off_test(sp, o);
  std::printf("leak_off ok=%d perimeter_mm=%.1f diffusivity_m2_s=%.4g coefficient=%.4g\n", r.ok ? 1 : 0,
              1e3 * r.perimeter, r.diffusivity, r.coefficient);
  for (int q = 0; q < 4; ++q) {
    std::printf("leak_off_part from_mm=%.2f slope=%.3f\n", 1e3 * r.part_length[q], r.part_slope[q]);
  }
  std::printf("leak_off_slope window_mm=4-10 value=%.3f\n", r.slope);
  return r.ok ? 0 : 1;
}
