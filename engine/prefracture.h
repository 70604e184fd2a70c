#pragma once
// Geometry of a pre-fracture band (PHYSICS.md 2): a rectangle of length
// 2 L_h and thickness L_t at angle theta, centred L_d along +x from the
// borehole centre (ox, oy).
#include <cmath>
#include <cstddef>
#include <vector>

#include "engine/scene.h"

namespace fracmap::engine {

// (x, y) in the band's own frame, m: along its length and across it (signed)
// from its centre.
struct BandPoint {
  double along = 0.0, across = 0.0;
};

inline BandPoint band_point(const PreFracture& pf, double ox, double oy, double x, double y) {
  const double ux = std::cos(pf.theta), uy = std::sin(pf.theta);
  const double rx = x - (ox + pf.distance), ry = y - oy;
  return {rx * ux + ry * uy, -rx * uy + ry * ux};
}

// True when (x, y) lies in the band, its thickness widened by `margin` on each side.
inline bool in_band(const PreFracture& pf, double ox, double oy, double x, double y,
                    double margin = 0.0) {
  const BandPoint b = band_point(pf, ox, oy, x, y);
  return std::fabs(b.along) <= pf.half_length && std::fabs(b.across) <= 0.5 * pf.thickness + margin;
}

// Index of the first band holding (x, y), or -1.
inline std::ptrdiff_t band_of(const std::vector<PreFracture>& bands, double ox, double oy, double x,
                              double y, double margin = 0.0) {
  for (std::size_t k = 0; k < bands.size(); ++k) {
    if (in_band(bands[k], ox, oy, x, y, margin)) return static_cast<std::ptrdiff_t>(k);
  }
  return -1;
}

}  // namespace fracmap::engine
