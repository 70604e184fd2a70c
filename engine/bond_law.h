#pragma once
// The parallel-bond law (PHYSICS.md 1): the incremental force update of
// one bond and its break test. Inline: the contact loop (bonded pairs in
// the pair list, contacts.cpp) and bond_forces (the rest, bonds.cpp) both
// call it, so both give the same bits and the hot loop keeps it inlined.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "engine/bonds.h"
#include "engine/relative_motion.h"

namespace fracmap::engine {

// Relative margin of the bond break test's bound: ~1e4 times the few
// roundings that separate it from the divided stresses.
inline constexpr double kBoundMargin = 1e-12;

// The arrays a parallel bond's force update reads and writes.
struct BondArrays {
  const double *stiff_n, *stiff_s, *stiff_m, *area, *inertia, *radius, *tensile, *shear;
  const double *inv_area, *r_over_inertia;
  double *fn, *fs, *m;
  std::uint8_t* at_strength;
  SlotLoad* load;
  explicit BondArrays(Bonds& bd)
      : stiff_n(bd.stiff_n.data()), stiff_s(bd.stiff_s.data()), stiff_m(bd.stiff_m.data()),
        area(bd.area.data()), inertia(bd.inertia.data()), radius(bd.radius.data()),
        tensile(bd.tensile_strength.data()), shear(bd.shear_strength.data()),
        inv_area(bd.inv_area.data()), r_over_inertia(bd.r_over_inertia.data()), fn(bd.fn.data()),
        fs(bd.fs.data()), m(bd.m.data()), at_strength(bd.at_strength.data()),
        load(bd.load.data()) {}
};

// The break test of bond k: sigma >= sigma_c or tau >= tau_c at its edge,
// with the stresses as bond_stress() computes them. afs = |F_s|, am = |M|.
inline bool at_bond_strength(const BondArrays& b, std::size_t k, double fn, double afs, double am) {
  const double sigma = -fn / b.area[k] + am * b.radius[k] / b.inertia[k];
  const double tau = afs / b.area[k];
  return sigma >= b.tensile[k] || tau >= b.shear[k];
}

// Force update of intact bond k between i < j: d the distance from i to j
// (floored above 0), (nx, ny) = (dx, dy)/d. Shared by the contact loop
// (bonded pairs in the pair list, whose contact reuses the normal) and
// bond_forces (the rest), so both give the same bits.
// Returns whether the bond reached its strength (break_bonds breaks it).
inline bool update_bond(const BondArrays& b, std::size_t k, std::uint32_t i, std::uint32_t j,
                        double nx, double ny, double d, double ri, double rj,
                        const Velocities& vel, double h) {
  double gap = d - ri - rj;
  double la = ri + 0.5 * gap, lb = rj + 0.5 * gap;
  RelativeMotion rm = relative_motion(vel, i, j, nx, ny, la, lb);
  // Per-bond constants (area, inertia and their stiffnesses) are fixed at
  // creation; the products are the same as computing them here.
  double fn = b.fn[k] - b.stiff_n[k] * rm.vn * h;
  double fs = b.fs[k] - b.stiff_s[k] * rm.vt * h;
  double mk = b.m[k] - b.stiff_m[k] * (vel.omega[j] - vel.omega[i]) * h;
  b.fn[k] = fn;
  b.fs[k] = fs;
  b.m[k] = mk;
  b.load[k] = {fn * nx - fs * ny, fn * ny + fs * nx, {-mk - la * fs, mk - lb * fs}};
  // Break test: sigma >= sigma_c or tau >= tau_c, with the edge stresses
  // as bond_stress() computes them (for positive strengths the same as a
  // ratio >= 1, without its two divisions). A bound from the reciprocals,
  // with a margin far above their rounding, clears the bonds far from
  // their strength; only the others pay the five divisions, so the
  // outcome is exactly that of the divisions.
  const double am = std::fabs(mk), afs = std::fabs(fs);
  const double s_n = -fn * b.inv_area[k], s_m = am * b.r_over_inertia[k];
  const bool near = s_n + s_m + kBoundMargin * (std::fabs(s_n) + s_m) >= b.tensile[k] ||
                    afs * b.inv_area[k] * (1.0 + kBoundMargin) >= b.shear[k];
  const bool at = near && at_bond_strength(b, k, fn, afs, am);
  b.at_strength[k] = at;
  return at;
}

}  // namespace fracmap::engine
