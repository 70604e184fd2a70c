#include "engine/band_sides.h"

#include <algorithm>
#include <cmath>

#include "engine/prefracture.h"

namespace fracmap::engine {

namespace {

// Upper minus lower centroid of bin b, false where a side is empty.
bool side_offset(const BandSides& s, const Particles& p, std::size_t b, double& dx, double& dy) {
  const auto& up = s.upper[b];
  const auto& lo = s.lower[b];
  if (up.empty() || lo.empty()) return false;
  double ux = 0.0, uy = 0.0, lx = 0.0, ly = 0.0;
  for (std::uint32_t i : up) {
    ux += p.x[i];
    uy += p.y[i];
  }
  for (std::uint32_t i : lo) {
    lx += p.x[i];
    ly += p.y[i];
  }
  const auto nu = static_cast<double>(up.size()), nl = static_cast<double>(lo.size());
  dx = ux / nu - lx / nl;
  dy = uy / nu - ly / nl;
  return true;
}

}  // namespace

BandSides choose_band_sides(const Particles& p, const PreFracture& pf, double ox, double oy,
                            double d, const ClassifyThresholds& th) {
  BandSides s;
  const double lh = pf.half_length;
  if (!(lh > 0.0)) return s;
  const std::size_t bins = band_bin_count(pf, d, th);
  s.upper.assign(bins, {});
  s.lower.assign(bins, {});
  s.dx0.assign(bins, 0.0);
  s.dy0.assign(bins, 0.0);
  const double inner = 0.5 * pf.thickness + th.band_margin_diameters * d;
  const double outer = inner + kSideDepthDiameters * d;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const BandPoint b = band_point(pf, ox, oy, p.x[i], p.y[i]);
    const double across = std::fabs(b.across);
    if (std::fabs(b.along) > lh || across <= inner || across >= outer) continue;
    const std::size_t k = band_bin_of(pf, bins, b.along);
    (b.across > 0.0 ? s.upper : s.lower)[k].push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t k = 0; k < bins; ++k) {
    double dx = 0.0, dy = 0.0;
    if (side_offset(s, p, k, dx, dy)) {
      s.dx0[k] = dx;
      s.dy0[k] = dy;
    }
  }
  return s;
}

void band_motion(const BandSides& sides, const Particles& p, const PreFracture& pf,
                 std::vector<double>& slip, std::vector<double>& opening) {
  const std::size_t bins = sides.upper.size();
  slip.assign(bins, 0.0);
  opening.assign(bins, 0.0);
  const double ux = std::cos(pf.theta), uy = std::sin(pf.theta);
  for (std::size_t k = 0; k < bins; ++k) {
    double dx = 0.0, dy = 0.0;
    if (!side_offset(sides, p, k, dx, dy)) continue;
    const double mx = dx - sides.dx0[k], my = dy - sides.dy0[k];
    slip[k] = mx * ux + my * uy;
    opening[k] = -mx * uy + my * ux;
  }
}

}  // namespace fracmap::engine
