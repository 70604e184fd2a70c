#pragma once
// The slip and opening of a pre-fracture band (issue 18): the relative
// motion of its two sides, per length bin of band_sample (classify.h),
// since the sides were chosen (the injection's start). A side of a bin is
// the disks just outside the band there: 0.5 L_t + margin < |across| <
// 0.5 L_t + margin + kSideDepthDiameters d, with the margin of the bins.
#include <cstdint>
#include <vector>

#include "engine/classify.h"
#include "engine/particles.h"
#include "engine/scene.h"

namespace fracmap::engine {

inline constexpr double kSideDepthDiameters = 2.0;  // -, depth of a side, in particle diameters

struct BandSides {
  std::vector<std::vector<std::uint32_t>> upper, lower;  // per bin, disks on the +across / -across side
  std::vector<double> dx0, dy0;  // m per bin, upper minus lower centroid when chosen (0: a side empty)
};

// The sides of `pf` on the current positions (borehole centre ox, oy; mean
// particle diameter d; bins and margin of `th`).
BandSides choose_band_sides(const Particles& p, const PreFracture& pf, double ox, double oy,
                            double d, const ClassifyThresholds& th);

// m per bin, since the sides were chosen: slip (the upper side's motion
// along the band relative to the lower side's) and opening (across, > 0
// apart). 0 in a bin where a side holds no disk.
void band_motion(const BandSides& sides, const Particles& p, const PreFracture& pf,
                 std::vector<double>& slip, std::vector<double>& opening);

}  // namespace fracmap::engine
