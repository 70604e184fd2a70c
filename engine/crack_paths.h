#pragma once
// Crack paths against a pre-fracture's band, for the classification
// (engine/classify.cpp; docs/decisions/0008, 0016): chains of cracks within
// the link distance, the hydraulic fracture (paths at the borehole wall),
// its arrival at the band, the far-side paths and the strands that cross
// it or leave through its tips.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/analysis.h"

namespace fracmap::engine::paths {

// The pre-fracture's frame; across > 0 on the borehole's side.
struct Frame {
  double px = 0.0, py = 0.0, st = 0.0, ct = 1.0, side = 1.0;
  double lh = 0.0, half_t = 0.0, d = 0.0, link = 0.0;
  double along(double x, double y) const { return (x - px) * ct + (y - py) * st; }
  double across(double x, double y) const { return side * (-(x - px) * st + (y - py) * ct); }
  // Along the band, the shift dal + dac cot(theta) that a straight path
  // parallel to x keeps at 0 between two points (dac raw, not side-flipped):
  // the offset of a re-initiation, and from the arrival crack to where its
  // line meets the mid-line. Near-parallel bands (|sin| < 0.1) keep dal.
  double straight_shift(double dal, double dac) const { return std::fabs(st) >= 0.1 ? dal + dac * ct / st : dal; }
};

// The injection cracks, time-ordered, in the frame.
struct Cracks {
  std::vector<double> t, x, y, along, across, size;
  std::vector<std::uint8_t> band;      // inside this band's outline
  std::vector<std::uint8_t> any_band;  // marked in_band (any band)
  std::vector<std::uint8_t> tensile;
  std::size_t size_n() const { return t.size(); }
};

// What the first n cracks show about the fracture and the band.
struct Geometry {
  std::size_t hydraulic_cracks = 0;
  std::size_t arrival = 0;  // index of the arrival crack; n: not reached
  bool reached = false;
  std::size_t far_cracks = 0, crossing_cracks = 0, tip_cracks = 0;
  double far_reach = 0.0;
  std::size_t through_strands = 0, tip_strands = 0;
  std::size_t first_root = 0;  // index of the earliest crossing root; n: none
  std::vector<std::uint8_t> on_fracture;  // per crack of the n: on the hydraulic fracture's paths
  bool crossing() const { return reached && through_strands + tip_strands > 0; }
};

// Single-linkage components of points closer than `link`: label[i] is the
// smallest index of i's component.
std::vector<std::size_t> link_components(const std::vector<double>& x, const std::vector<double>& y, double link);

// What the first n cracks of `c` show (the paths as they were when the n-th
// crack formed).
Geometry crack_geometry(const Cracks& c, std::size_t n, const Frame& f, double bx, double by,
                        double borehole_radius, const ClassifyThresholds& th);

}  // namespace fracmap::engine::paths
